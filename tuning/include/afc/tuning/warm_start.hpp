// A warm start for the seed-000 tuner: initial consequents theta(0) identified by least squares
// (identification.hpp) from a run of the configured controller, instead of the design's random
// draw (seed 000's Design Algorithm, Step 4).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "afc/tuning/identification.hpp"

namespace afc::tuning {

struct ConsequentWarmStart {
  /// h x (n + 2), ready for GpRobustFnnParams::initial_consequents: theta_0 = the fit of f,
  /// theta_{n+1} = the fit of g, theta_1..theta_n the design's (they multiply x_delta = 0 with
  /// the affine nominal point and never move). Blocks longer than their radius m_theta_k are
  /// scaled onto it (valid for every zeta in [1, 2]).
  Eigen::MatrixXd consequents;
  /// The logged data: firing strengths wbar_k(x_k, u_0 = 0) (N x h, normalised), and the targets
  /// f(x_k), g(x_k) of the plant model at the logged states.
  Eigen::SparseMatrix<double> firing;
  Eigen::VectorXd f_targets;
  Eigen::VectorXd g_targets;
  IdentificationResult f_fit;  ///< zero-order consequents (h x 1) of f, before any scaling
  IdentificationResult g_fit;  ///< the same for g
  bool f_scaled = false;       ///< theta_0 was scaled onto its radius
  bool g_scaled = false;
  double ridge = 0.0;  ///< the ridge lambda the fits used
};

/// Simulates the configured controller (problem.spec designed as given) on the nominal plant and
/// scenario, logs the states at every `log_every`-th controller sample and fits the consequents of
/// the controller's own rule grid to f(x) and g(x) of the plant (x_n' = f + g u + d) by
///   min ||Phi theta - y||^2 + ridge ||theta||^2  (SuiteSparseQR),
/// ridge > 0 because most of the 125 rules see almost no data on one trajectory.
/// Throws std::invalid_argument("tuning.warm_start: reason") unless the plant is a SISO
/// companion-form plant and the nominal point is the affine one (u_0 = 0).
ConsequentWarmStart identify_consequent_warm_start(const TuningProblem& problem,
                                                   double ridge = 1e-6, int log_every = 10);

}  // namespace afc::tuning

// The H-infinity norm of a stable continuous-time LTI system G(s) = C (sI - A)^{-1} B + D.
#pragma once

#include <Eigen/Core>
#include <string>

namespace afc::design {

struct HInfinityNormResult {
  bool ok = false;
  std::string reason;           ///< when !ok: bad sizes, non-finite data, A not Hurwitz
  double norm = 0.0;            ///< sup_w sigma_max(G(jw)), to the requested relative tolerance
  double peak_frequency = 0.0;  ///< a frequency w [rad/s] where it is attained (0 for DC)
  double upper_bound = 0.0;     ///< the bracket [norm, upper_bound] at termination
  int iterations = 0;
};

/// Boyd-Balakrishnan / Bruinsma-Steinbuch two-step iteration: gamma is a lower bound from
/// frequency evaluations; the Hamiltonian
///   H(gamma) = [A + B R^-1 D^T C,  B R^-1 B^T;  -C^T (I + D R^-1 D^T) C,  -(A + B R^-1 D^T C)^T],
///   R = gamma^2 I - D^T D,
/// has eigenvalues on the imaginary axis exactly when gamma < ||G||_inf; their frequencies give
/// the next evaluation points (midpoints), and the lower bound converges quadratically.
HInfinityNormResult hinf_norm(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                              const Eigen::MatrixXd& c, const Eigen::MatrixXd& d,
                              double relative_tolerance = 1e-10);

/// sigma_max(C (j w I - A)^{-1} B + D).
double frequency_response_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& c, const Eigen::MatrixXd& d, double omega);

}  // namespace afc::design

// Parameter sets of the papers' examples: the printed values plus the specs' recommended defaults
// for what the papers leave out. The reproductions (afc reproduce), the tests and the benchmarks
// all use these, so each measures the same controller.
#pragma once

#include <Eigen/Core>

#include "afc/design/lyapunov.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"

namespace afc::examples {

/// A small seed-000 controller (3 x 3 x 2 rules) with a smooth variable-structure term and every
/// block adapting.
inline runtime::GpRobustFnnParams seed000_smooth_params() {
  runtime::GpRobustFnnParams p;
  p.order = 2;
  p.sample_time = 1e-3;
  runtime::InputPartition x{{-0.5, 0.0, 0.5}, {0.5, 0.5, 0.5}};
  runtime::InputPartition u{{-10.0, 10.0}, {20.0, 20.0}};
  p.partitions = {x, x, u};
  p.kappa = Eigen::Vector2d(1.0, 2.0);
  p.lyapunov_p = (Eigen::Matrix2d() << 15, 5, 5, 5).finished();
  p.lyapunov_q = 10.0 * Eigen::Matrix2d::Identity();
  p.initial_consequents.resize(18, 4);
  for (int i = 0; i < 18; ++i) {
    p.initial_consequents.row(i) << 0.1 * i - 0.8, 0.05 * i, -0.03 * i, 0.8 + 0.01 * i;
  }
  p.radii = Eigen::Vector4d(30, 30, 30, 15);
  p.boundary_layer = 5.0;  // smooth variable-structure term, so u is differentiable
  p.switching_gain = 2.0;
  p.nominal_point = runtime::NominalPoint::kPreviousSample;  // every block adapts and x_delta != 0
  return p;
}

/// Seed 001 Ex. 2 (two-link arm): K_c = [169, 26], K_o = [80, 1600], P from Q = I, 2-D sets
/// {-1, 0, 1} with widths 0.4 / 0.8, u-sets {-20, 0, 20} / 8.49 (specs A17), g weights at the
/// nominal g_i(q2 = 0), robust compensator.
inline runtime::ObserverIt2FnnParams seed001_example2_params() {
  runtime::ObserverIt2FnnParams p;
  p.subsystems = 2;
  p.order = 2;
  p.sample_time = 1e-3;
  p.kc = Eigen::Vector2d(169, 26);
  p.ko = Eigen::Vector2d(80, 1600);
  Eigen::Matrix2d ac, ao;
  ac << 0, 1, -169, -26;
  ao << -80, 1, -1600, 0;
  p.pc = design::solve_continuous_lyapunov(ac, Eigen::Matrix2d::Identity()).x;
  p.po = design::solve_continuous_lyapunov(ao, Eigen::Matrix2d::Identity()).x;
  const runtime::PairPartition pair{{-1, 0, 1}, {-1, 0, 1}, {0.4, 0.4, 0.4}, {0.8, 0.8, 0.8}};
  const runtime::PairPartition input{{-20, 0, 20}, {}, {8.49, 8.49, 8.49}, {8.49, 8.49, 8.49}};
  const double nominal_g[2] = {0.795799, 4.445370};  // g_i at q2 = 0 (specs 8.2)
  for (int i = 0; i < 2; ++i) {
    runtime::ObserverIt2FnnChannel c;
    c.f_sets = {pair, pair, input};
    c.f_inputs = {0, 1, 2, 3, 4 + (1 - i)};  // both state estimates and the other link's u
    c.g_sets = {pair, pair};
    c.g_inputs = {0, 1, 2, 3};
    c.theta_f0 = Eigen::VectorXd::Zero(2 * 27 + 2);
    c.theta_f0.tail(2).setConstant(0.5);
    c.theta_g0 = Eigen::VectorXd::Constant(2 * 9 + 2, nominal_g[i]);
    c.theta_g0.tail(2).setConstant(0.5);
    p.channels.push_back(c);
  }
  p.gamma_f = p.gamma_g = 10.0;
  p.gamma_ef = p.gamma_eg = p.gamma_d = 0.1;
  p.eps = 1e-3;
  p.weight_g_min = 0.3;
  p.weight_g_max = 8.0;
  p.compensator = runtime::CompensatorForm::kRobust;
  return p;
}

/// Seed 002 case 1 (pendulum) with the specs' section 10 defaults: 5 x 5 grid, mu = 0.5,
/// eps_G = 0.1, varpi = 0.05, m = (50, 20, 100), zeta = 1.5, theta_g(0) = 1.
inline runtime::HybridPetriFnnParams seed002_case1_params(double alpha) {
  runtime::HybridPetriFnnParams p;
  p.outputs = 1;
  p.order = 2;
  p.sample_time = 1e-3;
  p.partitions = {{{-0.4, -0.2, 0.0, 0.2, 0.4}, {0.2, 0.2, 0.2, 0.2, 0.2}},
                  {{-1.0, -0.5, 0.0, 0.5, 1.0}, {0.5, 0.5, 0.5, 0.5, 0.5}}};
  p.kc = Eigen::Vector2d(144, 24);
  p.ko = Eigen::Vector2d(60, 900);
  p.initial_estimate = Eigen::Vector2d(0.1, 0.0);
  p.alpha = alpha;
  p.rho = Eigen::VectorXd::Constant(1, 20.0);
  p.varpi = Eigen::VectorXd::Constant(1, 0.05);
  p.theta_f0 = Eigen::MatrixXd::Zero(25, 1);
  p.theta_g0 = Eigen::MatrixXd::Ones(25, 1);
  p.theta_d0 = Eigen::MatrixXd::Zero(25, 1);
  return p;
}

/// Seed 004 (two-link arm): 3 sets per state (81 rules), theta_gii(0) = 1 (specs B.10 item 4).
inline runtime::MimoRegularisedFuzzyParams seed004_params(double input_bound) {
  runtime::MimoRegularisedFuzzyParams p;
  p.outputs = 2;
  p.sample_time = 1e-4;
  const runtime::InputPartition mf{{-1.25, 0.0, 1.25}, {0.6, 0.6, 0.6}};
  p.partitions = {mf, mf, mf, mf};
  p.lambda = Eigen::Vector2d(25, 25);
  p.k0 = Eigen::Vector2d(15, 15);
  p.theta_f0 = Eigen::MatrixXd::Zero(81, 2);
  p.theta_g0 = Eigen::MatrixXd::Zero(81, 4);
  p.theta_g0.col(0).setOnes();  // theta_g11(0) = 1, theta_g22(0) = 1 (specs B.10 item 4)
  p.theta_g0.col(3).setOnes();
  p.eta_f = p.eta_g = 0.5;
  p.eta_0 = 0.2;
  p.eps0 = 1e-3;
  p.epsbar_f = Eigen::Vector2d(0.2, 0.2);
  p.epsbar_g = 0.2 * Eigen::Matrix2d::Ones();
  p.input_bound = input_bound;
  return p;
}

// The example's fuzzy-neural part (specs 7.7, 7.8): five Gaussians (s.d. 0.03) per input with
// saturating outer sets, 125 rules, c_hat(0) = 10, P1(0) = I, alpha0 = k0 = 1.
inline runtime::FuzzyNeuralPart seed003_fuzzy_neural(runtime::FuzzyNeuralLaw law) {
  runtime::FuzzyNeuralPart f;
  f.enabled = true;
  const std::vector<double> w(5, 0.03);
  f.partitions = {{{-0.1, -0.05, 0.0, 0.05, 0.1}, w, true},
                  {{-0.1, -0.05, 0.0, 0.05, 0.1}, w, true},
                  {{0.9, 0.95, 1.0, 1.05, 1.1}, w, true}};
  f.law = law;
  return f;
}

/// Seed 003 (54) on the gyroscope surrogate: error gains F = (15, 75, 125), B^T P with P = P_c5
/// solving Lambda_c5^T P + P Lambda_c5 = -I (specs 3.5), eps = 0.8, Gamma = 2.
inline runtime::HInfinityTrackingParams seed003_params(double rho, double sample_time) {
  runtime::HInfinityTrackingParams p;
  p.rho = rho;
  p.sample_time = sample_time;
  const Eigen::Matrix3d lambda_c5 =
      (Eigen::Matrix3d() << -15, -75, -125, 1, 0, 0, 0, 1, 0).finished();
  const Eigen::MatrixXd pc5 =
      design::solve_continuous_lyapunov(lambda_c5, Eigen::Matrix3d::Identity()).x;
  p.bt_p = (Eigen::RowVector3d(1, 0, 1) * pc5).transpose();
  return p;
}

}  // namespace afc::examples

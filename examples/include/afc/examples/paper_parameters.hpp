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

/// A seed-001 pair set: N centres evenly spread on [-1, 1] on the diagonal (specs A11), interval
/// widths [narrow, wide] (type 1 when equal).
inline runtime::PairPartition seed001_pair(int sets, double narrow, double wide) {
  runtime::PairPartition p;
  for (int k = 0; k < sets; ++k) {
    const double c = sets == 1 ? 0.0 : -1.0 + 2.0 * k / (sets - 1);
    p.centre_p.push_back(c);
    p.centre_q.push_back(c);
    p.narrow.push_back(narrow);
    p.wide.push_back(wide);
  }
  return p;
}

/// theta = [w_r, w_l, q_r, q_l] with every weight `w` and q = 1/2 (specs A19).
inline Eigen::VectorXd seed001_theta(std::size_t rules, double w) {
  Eigen::VectorXd t = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(2 * rules + 2), w);
  t.tail(2).setConstant(0.5);
  return t;
}

/// Companion and observer Lyapunov matrices for gains kc (last row -kc^T) and ko (first column
/// -ko), Q_c = Q_o = q I.
inline void seed001_lyapunov(runtime::ObserverIt2FnnParams& p, double q) {
  const Eigen::Index n = p.kc.size();
  Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(n, n), ao = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i)
    ac(i, i + 1) = ao(i, i + 1) = 1.0;
  ac.row(n - 1) = -p.kc.transpose();
  ao.col(0) = -p.ko;
  p.pc = design::solve_continuous_lyapunov(ac, q * Eigen::MatrixXd::Identity(n, n)).x;
  p.po = design::solve_continuous_lyapunov(ao, q * Eigen::MatrixXd::Identity(n, n)).x;
}

/// Seed 001 Ex. 2 (two-link arm): K_c = [169, 26], K_o = [80, 1600], P from Q = I, `sets` 2-D sets
/// per pair with widths [narrow, wide] (design sections: 3 sets, 0.4 / 0.8), u-sets
/// {-20, 0, 20} / 8.49 (specs A17), g weights at the nominal g_i(q2 = 0), robust compensator.
inline runtime::ObserverIt2FnnParams seed001_example2_params(int sets = 3, double narrow = 0.4,
                                                             double wide = 0.8) {
  runtime::ObserverIt2FnnParams p;
  p.subsystems = 2;
  p.order = 2;
  p.sample_time = 1e-3;
  p.kc = Eigen::Vector2d(169, 26);
  p.ko = Eigen::Vector2d(80, 1600);
  seed001_lyapunov(p, 1.0);
  const runtime::PairPartition pair = seed001_pair(sets, narrow, wide);
  const runtime::PairPartition input{{-20, 0, 20}, {}, {8.49, 8.49, 8.49}, {8.49, 8.49, 8.49}};
  const double nominal_g[2] = {0.795799, 4.445370};  // g_i at q2 = 0 (specs 8.2)
  const std::size_t pair_rules = static_cast<std::size_t>(sets * sets);
  for (int i = 0; i < 2; ++i) {
    runtime::ObserverIt2FnnChannel c;
    c.f_sets = {pair, pair, input};
    c.f_inputs = {0, 1, 2, 3, 4 + (1 - i)};  // both state estimates and the other link's u
    c.g_sets = {pair, pair};
    c.g_inputs = {0, 1, 2, 3};
    c.theta_f0 = seed001_theta(3 * pair_rules, 0.0);
    c.theta_g0 = seed001_theta(pair_rules, nominal_g[i]);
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

/// Seed 001 Ex. 1 (flexible joint, z coordinates, g = 1 known): pairs (z1, z2), (z3, z4) with 3
/// sets, Q_c = Q_o = 1e-3 I, gamma_Ef = gamma_d = 0.5, gamma_f = 0.1, compensator (52) (tanh,
/// literal). `printed_p`: the gains the printed P matrices imply (poles -8, -8, -9, -9 and -25),
/// else the text's (poles -10 and -20); specs A2.
inline runtime::ObserverIt2FnnParams seed001_example1_params(bool printed_p) {
  runtime::ObserverIt2FnnParams p;
  p.subsystems = 1;
  p.order = 4;
  p.sample_time = 1e-3;
  p.kc = printed_p ? Eigen::Vector4d(5184, 2448, 433, 34) : Eigen::Vector4d(10000, 4000, 600, 40);
  p.ko = printed_p ? Eigen::Vector4d(100, 3750, 62500, 390625)
                   : Eigen::Vector4d(80, 2400, 32000, 160000);
  seed001_lyapunov(p, 1e-3);
  runtime::ObserverIt2FnnChannel c;
  const runtime::PairPartition pair = seed001_pair(3, 0.4, 0.8);
  c.f_sets = {pair, pair};
  c.f_inputs = {0, 1, 2, 3};
  c.theta_f0 = seed001_theta(9, 0.0);
  c.known_g = 1.0;
  p.channels.push_back(c);
  p.gamma_f = 0.1;
  p.gamma_ef = 0.5;
  p.gamma_d = 0.5;
  p.gamma_eg = 0.0;
  p.eps = 1e-3;
  p.compensator = runtime::CompensatorForm::kLiteral;
  p.smoothing = 1.0;  // tanh(s), eq. (52)
  return p;
}

/// Seed 001 Ex. 3 (coupled pendulums, g_i = 1 / (c m l^2) = 0.2 known): K_c = [10000, 200],
/// K_o = [1100, 302500], Q = I, f_i over both pairs, gamma_f = 5, gamma_Ef = 0.05, gamma_d = 0.05
/// (not given; specs A18).
inline runtime::ObserverIt2FnnParams seed001_example3_params(int sets = 3, double narrow = 0.4,
                                                             double wide = 0.8) {
  runtime::ObserverIt2FnnParams p;
  p.subsystems = 2;
  p.order = 2;
  p.sample_time = 1e-3;
  p.kc = Eigen::Vector2d(10000, 200);
  p.ko = Eigen::Vector2d(1100, 302500);
  seed001_lyapunov(p, 1.0);
  const runtime::PairPartition pair = seed001_pair(sets, narrow, wide);
  for (int i = 0; i < 2; ++i) {
    runtime::ObserverIt2FnnChannel c;
    c.f_sets = {pair, pair};
    c.f_inputs = {0, 1, 2, 3};
    c.theta_f0 = seed001_theta(static_cast<std::size_t>(sets * sets), 0.0);
    c.known_g = 0.2;
    p.channels.push_back(c);
  }
  p.gamma_f = 5.0;
  p.gamma_ef = 0.05;
  p.gamma_d = 0.05;
  p.gamma_eg = 0.0;
  p.eps = 1e-3;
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

/// Seed 002 with two outputs (case 2 and Example 2): 3 Gaussians per estimated state (angles
/// {-0.5, 0, 0.5} / 0.5, rates {-1, 0, 1} / 1; 81 rules, specs section 10), K_c = [144, 24],
/// K_o = [60, 900], theta_g(0) = the given 2 x 2 gain in every rule, theta_f(0) = theta_D(0) = 0.
/// The bounds follow the spec's sizing rule m >= sqrt(h) max |target| (sqrt(81) = 9).
inline runtime::HybridPetriFnnParams seed002_two_output_params(double alpha, double rho,
                                                               const Eigen::Matrix2d& g0,
                                                               const Eigen::Vector4d& x_hat0,
                                                               const Eigen::Vector3d& radii) {
  runtime::HybridPetriFnnParams p;
  p.outputs = 2;
  p.order = 2;
  p.sample_time = 1e-3;
  const runtime::InputPartition angle{{-0.5, 0.0, 0.5}, {0.5, 0.5, 0.5}};
  const runtime::InputPartition rate{{-1.0, 0.0, 1.0}, {1.0, 1.0, 1.0}};
  p.partitions = {angle, rate, angle, rate};
  p.kc = Eigen::Vector2d(144, 24);
  p.ko = Eigen::Vector2d(60, 900);
  p.initial_estimate = x_hat0;
  p.alpha = alpha;
  p.rho = Eigen::Vector2d::Constant(rho);
  p.varpi = Eigen::Vector2d::Constant(0.05);
  p.theta_f0 = Eigen::MatrixXd::Zero(81, 2);
  p.theta_g0 = Eigen::MatrixXd::Zero(81, 4);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      p.theta_g0.col(i * 2 + j).setConstant(g0(i, j));
  p.theta_d0 = Eigen::MatrixXd::Zero(81, 2);
  p.band_f = {radii[0], 1.5};
  p.band_g = {radii[1], 1.5};
  p.band_d = {radii[2], 1.5};
  return p;
}

/// Seed 002 case 2 (coupled pendulums, G = 6 I): f up to ~25, u* up to ~20: m = (250, 60, 200);
/// alpha is not stated for case 2 (0.3 as in case 1), rho = 15.
inline runtime::HybridPetriFnnParams seed002_case2_params(double alpha) {
  return seed002_two_output_params(alpha, 15.0, 6.0 * Eigen::Matrix2d::Identity(),
                                   Eigen::Vector4d(0.1, 0.0, -0.1, 0.0),
                                   Eigen::Vector3d(250, 60, 200));
}

/// Seed 002 Example 2 (rigid arm): nothing is given; theta_g(0) = M^{-1}(0) = [8 -28; -28 110.5]
/// (|g22| ~ 110: m_g = 1000); the spec's run needed a small rho and alpha near 1 to stay bounded.
inline runtime::HybridPetriFnnParams seed002_robot_params(double alpha, double rho,
                                                          const Eigen::Vector4d& x_hat0) {
  return seed002_two_output_params(alpha, rho, (Eigen::Matrix2d() << 8, -28, -28, 110.5).finished(),
                                   x_hat0, Eigen::Vector3d(500, 1000, 200));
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

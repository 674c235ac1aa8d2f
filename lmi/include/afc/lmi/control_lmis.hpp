// Control LMIs built on Problem: Lyapunov stability, bounded real lemma, T-S quadratic stability
// and parallel distributed compensation (PDC) synthesis.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "afc/lmi/problem.hpp"

namespace afc::lmi {

struct LyapunovLmiResult {
  Solution solution;
  Eigen::MatrixXd p;
};

/// min tr P s.t. P >= I, A^T P + P A + 2 alpha P <= -I (decay rate alpha >= 0: every trajectory
/// of x' = A x decays at least like e^{-alpha t}). Infeasible when A is not alpha-stable.
LyapunovLmiResult min_trace_lyapunov(const Eigen::MatrixXd& a, double decay_rate = 0.0);

/// Quadratic stability of the T-S model x' = sum_i h_i(z) A_i x: a common P >= I with
/// A_i^T P + P A_i <= -I for every rule (min tr P).
LyapunovLmiResult ts_quadratic_stability(const std::vector<Eigen::MatrixXd>& a);

struct BoundedRealResult {
  Solution solution;
  double gamma = 0.0;
  Eigen::MatrixXd p;
};

/// Bounded real lemma: min gamma s.t. P >= 0 and
///   [A^T P + P A,  P B,      C^T;
///    B^T P,        -gamma I, D^T;
///    C,            D,        -gamma I] <= 0,
/// whose optimum is the H-infinity norm of (A, B, C, D) for a stable A.
BoundedRealResult bounded_real_gamma(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                     const Eigen::MatrixXd& c, const Eigen::MatrixXd& d);

struct PdcResult {
  Solution solution;
  std::vector<Eigen::MatrixXd> gains;  ///< K_i of u = -sum_i h_i K_i x
  Eigen::MatrixXd p;                   ///< the common Lyapunov matrix X^{-1}
  bool certified = false;              ///< the closed-loop conditions re-checked with P and K_i
};

/// PDC state feedback for x' = sum_i h_i (A_i x + B_i u) (Wang, Tanaka & Griffin 1996): with
/// X = P^{-1} >= I and M_i = K_i X,
///   A_i X + X A_i^T - B_i M_i - M_i^T B_i^T <= -I                    for every i,
///   (A_i + A_j) X + X (A_i + A_j)^T - B_i M_j - M_j^T B_i^T - B_j M_i - M_i^T B_j^T <= 0   i < j.
/// (The conditions are homogeneous in (X, M), so the unit margins lose no generality.)
PdcResult pdc_synthesis(const std::vector<Eigen::MatrixXd>& a,
                        const std::vector<Eigen::MatrixXd>& b);

/// The relaxed PDC conditions of Tanaka, Ikeda & Wang (1998): with s the largest number of rules
/// that fire at once (s >= 1) and a slack Y >= 0,
///   A_i X + X A_i^T - B_i M_i - M_i^T B_i^T + (s - 1) Y <= -I,
///   (A_i + A_j) X + X (A_i + A_j)^T - B_i M_j - M_j^T B_i^T - B_j M_i - M_i^T B_j^T - 2 Y <= 0,
/// which are feasible whenever the basic conditions are (Y = 0) and often when they are not.
PdcResult pdc_synthesis_relaxed(const std::vector<Eigen::MatrixXd>& a,
                                const std::vector<Eigen::MatrixXd>& b, int simultaneous_rules);

struct RiccatiInequalityResult {
  Solution solution;
  Eigen::MatrixXd x;
  bool feasible = false;
};

/// Existence check for the H-infinity Riccati inequality
///   A^T X + X A + X B B^T X / gamma^2 + C^T C < 0,  X > 0,
/// through its Schur-complement LMI [A^T X + X A + C^T C, X B; B^T X, -gamma^2 I] <= -margin I with
/// X >= margin I: feasible exactly when A is stable and ||C (sI - A)^{-1} B||_inf < gamma
/// (strict bounded real lemma).
RiccatiInequalityResult hinf_riccati_inequality(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                const Eigen::MatrixXd& c, double gamma,
                                                double margin = 1e-6);

struct ObserverLmiResult {
  Solution solution;
  Eigen::MatrixXd gain;  ///< L: the error e = x - x_hat obeys e' = (A - L C) e
  Eigen::MatrixXd p;
};

/// Observer gain synthesis: P >= I, A^T P + P A - C^T Y^T - Y C + 2 alpha P <= -I with Y = P L,
/// so A - L C is stable with decay rate alpha (min tr P).
ObserverLmiResult observer_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                double decay_rate = 0.0);

struct StateFeedbackLmiResult {
  Solution solution;
  Eigen::MatrixXd gain;     ///< K of u = -K x: A - B K has decay rate >= alpha
  Eigen::MatrixXd x;        ///< X = P^{-1}: (A - B K) X + X (A - B K)^T + 2 alpha X <= -I
  double gain_bound = 0.0;  ///< mu: ||K||_2^2 <= mu (from K X K^T <= mu I and X >= I)
  bool certified = false;   ///< A - B K rechecked with P = X^{-1} in double arithmetic (to
                            ///< 1e-7 relative: the decay condition is active at the optimum)
};

/// Smallest-gain state feedback with a guaranteed decay rate: with X >= I and M = K X,
///   A X + X A^T - B M - M^T B^T + 2 alpha X <= -I,   [mu I, M; M^T, X] >= 0,   min mu,
/// so every trajectory of x' = (A - B K) x decays at least like e^{-alpha t} with the smallest
/// gain bound the conditions allow (the Schur complement gives K X K^T <= mu I, hence
/// ||K||^2 <= mu). Infeasible when (A, B) cannot be alpha-stabilised.
StateFeedbackLmiResult min_gain_state_feedback(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double decay_rate);

}  // namespace afc::lmi

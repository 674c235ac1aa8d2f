// Gains of companion-form error dynamics from an LMI synthesis (the alternative to placing the
// poles by hand): the smallest-gain feedback of the chain of integrators with a guaranteed decay
// rate, and the LMI certificate of a decay rate for a given Lambda.
#pragma once

#include <Eigen/Core>
#include <string>

namespace afc::design {

/// kappa (s^n + kappa_n s^{n-1} + ... + kappa_1 is the error polynomial) from
/// lmi::min_gain_state_feedback on the chain of integrators x' = J x + e_n v with decay rate 1,
/// then scaled in time to the decay rate `rate`: kappa_k = kappa'_k rate^(n-k+1), whose roots are
/// rate times the unit-rate roots. (Solving directly at a large rate is badly scaled — the gains
/// span rate^n — and CSDP loses accuracy; the time scaling is exact.) Throws
/// std::invalid_argument for order < 1 or rate <= 0, std::runtime_error when the LMI fails.
Eigen::VectorXd companion_gains_lmi(int order, double rate);

/// What an LMI says about the decay rate of x' = Lambda x.
struct DecayCertificate {
  bool feasible = false;  ///< P >= I, Lambda^T P + P Lambda + 2 alpha P <= -I solved and verified
  double margin = 0.0;    ///< lambda_min of -(Lambda^T P + P Lambda + 2 alpha P), rechecked
  std::string reason;     ///< why not, when infeasible
};

/// Certifies that every trajectory of x' = lambda x decays at least like e^{-alpha t} (alpha >= 0)
/// with lmi::min_trace_lyapunov, rechecking the returned P in double arithmetic.
DecayCertificate certify_decay_rate(const Eigen::MatrixXd& lambda, double alpha);

}  // namespace afc::design

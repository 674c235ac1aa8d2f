#include "afc/design/lmi_gains.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "afc/lmi/control_lmis.hpp"
#include "afc/lmi/definiteness.hpp"

namespace afc::design {

Eigen::VectorXd companion_gains_lmi(int order, double rate) {
  if (order < 1)
    throw std::invalid_argument("order: must be >= 1");
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("pole_rate: must be finite and > 0");
  Eigen::MatrixXd chain = Eigen::MatrixXd::Zero(order, order);
  for (int i = 0; i + 1 < order; ++i)
    chain(i, i + 1) = 1.0;
  Eigen::MatrixXd input = Eigen::MatrixXd::Zero(order, 1);
  input(order - 1, 0) = 1.0;
  const lmi::StateFeedbackLmiResult unit = lmi::min_gain_state_feedback(chain, input, 1.0);
  if (!unit.solution.ok() || !unit.certified) {
    throw std::runtime_error(
        "gain_design: the unit-rate LMI failed: " +
        (unit.solution.reason.empty() ? std::string("not certified") : unit.solution.reason));
  }
  // J - e_n K is the companion matrix with last row -K, so kappa' = K; then scale time.
  Eigen::VectorXd kappa(order);
  for (int k = 0; k < order; ++k)
    kappa[k] = unit.gain(0, k) * std::pow(rate, order - k);
  return kappa;
}

DecayCertificate certify_decay_rate(const Eigen::MatrixXd& lambda, double alpha) {
  if (lambda.rows() != lambda.cols() || lambda.rows() == 0)
    throw std::invalid_argument("Lambda: must be square");
  if (!(alpha >= 0.0) || !std::isfinite(alpha))
    throw std::invalid_argument("decay rate: must be finite and >= 0");
  DecayCertificate out;
  const lmi::LyapunovLmiResult r = lmi::min_trace_lyapunov(lambda, alpha);
  if (!r.solution.ok()) {
    out.reason = r.solution.reason;
    return out;
  }
  const Eigen::MatrixXd lyap = lambda.transpose() * r.p + r.p * lambda + 2.0 * alpha * r.p;
  const lmi::DefinitenessCheck check =
      lmi::check_positive_definite(-0.5 * (lyap + lyap.transpose()));
  out.margin = check.min_eigenvalue;
  out.feasible = check.holds;
  if (!out.feasible)
    out.reason = "the solver's P does not prove the decay rate: " + check.reason;
  return out;
}

}  // namespace afc::design

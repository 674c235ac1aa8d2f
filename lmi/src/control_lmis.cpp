#include "afc/lmi/control_lmis.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "afc/lmi/definiteness.hpp"

namespace afc::lmi {
namespace {

Expression trace_of(const Expression& p) {
  Expression t(Eigen::MatrixXd::Zero(1, 1));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    Eigen::MatrixXd pick = Eigen::MatrixXd::Zero(1, p.rows());
    pick(0, i) = 1.0;
    t += pick * p * pick.transpose();
  }
  return t;
}

Eigen::MatrixXd value_of(const Expression& e, const Solution& s) {
  return e.evaluate(s.y);
}

}  // namespace

namespace {

// A common P >= I with A_i^T P + P A_i + 2 alpha P <= -I for every A_i, minimising tr P.
LyapunovLmiResult common_lyapunov(const std::vector<Eigen::MatrixXd>& a, double decay_rate) {
  const Eigen::Index n = a[0].rows();
  Problem problem;
  const Expression p = problem.symmetric(static_cast<int>(n), "P");
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  problem.require_positive(p - Expression(identity), 0.0, "P >= I");
  for (std::size_t i = 0; i < a.size(); ++i) {
    problem.require_negative(
        a[i].transpose() * p + p * a[i] + 2.0 * decay_rate * p + Expression(identity), 0.0,
        a.size() == 1 ? "A^T P + P A + 2 alpha P <= -I" : "rule " + std::to_string(i));
  }
  problem.minimize(trace_of(p));
  LyapunovLmiResult out;
  out.solution = problem.solve();
  if (out.solution.ok())
    out.p = value_of(p, out.solution);
  return out;
}

}  // namespace

LyapunovLmiResult min_trace_lyapunov(const Eigen::MatrixXd& a, double decay_rate) {
  if (a.rows() != a.cols() || a.rows() == 0)
    throw std::invalid_argument("A must be square");
  return common_lyapunov({a}, decay_rate);
}

LyapunovLmiResult ts_quadratic_stability(const std::vector<Eigen::MatrixXd>& a) {
  if (a.empty())
    throw std::invalid_argument("T-S model: needs at least one rule");
  for (const auto& ai : a) {
    if (ai.rows() != a[0].rows() || ai.cols() != a[0].rows()) {
      throw std::invalid_argument("T-S model: every A_i must be n x n");
    }
  }
  return common_lyapunov(a, 0.0);
}

BoundedRealResult bounded_real_gamma(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                     const Eigen::MatrixXd& c, const Eigen::MatrixXd& d) {
  const Eigen::Index n = a.rows(), m = b.cols(), q = c.rows();
  if (a.cols() != n || b.rows() != n || c.cols() != n || d.rows() != q || d.cols() != m) {
    throw std::invalid_argument(
        "bounded real lemma: sizes must be A n x n, B n x m, C p x n, D p x m");
  }
  Problem problem;
  const Expression p = problem.symmetric(static_cast<int>(n), "P");
  const Expression gamma = problem.scalar("gamma");
  problem.require_positive(p, 0.0, "P >= 0");
  auto scaled_identity = [&](Eigen::Index k) {
    // gamma I_k as an expression: sum over the diagonal of gamma * e_i e_i^T.
    Expression e(Eigen::MatrixXd::Zero(k, k));
    for (Eigen::Index i = 0; i < k; ++i) {
      Eigen::MatrixXd col = Eigen::MatrixXd::Zero(k, 1);
      col(i, 0) = 1.0;
      e += col * gamma * col.transpose();
    }
    return e;
  };
  const Expression lmi = Expression::block({
      {a.transpose() * p + p * a, p * b, Expression(c.transpose())},
      {b.transpose() * p, -scaled_identity(m), Expression(d.transpose())},
      {Expression(c), Expression(d), -scaled_identity(q)},
  });
  problem.require_negative(lmi, 0.0, "bounded real lemma");
  problem.minimize(gamma);
  BoundedRealResult out;
  out.solution = problem.solve();
  if (out.solution.ok()) {
    out.gamma = value_of(gamma, out.solution)(0, 0);
    out.p = value_of(p, out.solution);
  }
  return out;
}

namespace {

PdcResult pdc_core(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b,
                   bool relaxed, int simultaneous_rules) {
  if (a.empty() || a.size() != b.size())
    throw std::invalid_argument("PDC: needs as many B_i as A_i (at least one)");
  if (relaxed && simultaneous_rules < 1)
    throw std::invalid_argument("PDC: simultaneous rules must be >= 1");
  const Eigen::Index n = a[0].rows(), m = b[0].cols();
  Problem problem;
  const Expression x = problem.symmetric(static_cast<int>(n), "X");
  std::vector<Expression> gains_x;
  for (std::size_t i = 0; i < a.size(); ++i) {
    gains_x.push_back(
        problem.full(static_cast<int>(m), static_cast<int>(n), "M" + std::to_string(i)));
  }
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const bool has_cross = a.size() > 1;
  const Expression slack = relaxed && has_cross ? problem.symmetric(static_cast<int>(n), "Y")
                                                : Expression(Eigen::MatrixXd::Zero(n, n));
  problem.require_positive(x - Expression(identity), 0.0, "X >= I");
  if (relaxed && has_cross)
    problem.require_positive(slack, 0.0, "Y >= 0");
  const double extra = relaxed ? static_cast<double>(simultaneous_rules - 1) : 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Expression bm = b[i] * gains_x[i];
    problem.require_negative(a[i] * x + x * a[i].transpose() - bm - bm.transpose() + extra * slack +
                                 Expression(identity),
                             0.0, "rule " + std::to_string(i));
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const Expression cross = (a[i] + a[j]) * x + x * (a[i] + a[j]).transpose() -
                               b[i] * gains_x[j] - (b[i] * gains_x[j]).transpose() -
                               b[j] * gains_x[i] - (b[j] * gains_x[i]).transpose();
      problem.require_negative(relaxed ? cross - 2.0 * slack : cross, 0.0,
                               "rules " + std::to_string(i) + "," + std::to_string(j));
    }
  }
  PdcResult out;
  out.solution = problem.solve();
  if (!out.solution.ok())
    return out;
  const Eigen::MatrixXd xv = value_of(x, out.solution);
  out.p = xv.inverse();
  out.p = 0.5 * (out.p + out.p.transpose());
  for (const auto& mx : gains_x)
    out.gains.push_back(value_of(mx, out.solution) * out.p);
  // Re-check with P = X^{-1} and K_i alone (no solver variables): every rule's own loop
  // G_ii = A_i - B_i K_i must satisfy G_ii^T P + P G_ii < 0 (both condition sets imply it), and
  // for the basic conditions the pairs (G_ij + G_ji)^T P + P (G_ij + G_ji) <= 0 as well.
  out.certified = check_positive_definite(out.p).holds;
  for (std::size_t i = 0; i < a.size() && out.certified; ++i) {
    const Eigen::MatrixXd gii = a[i] - b[i] * out.gains[i];
    out.certified = check_positive_definite(-(gii.transpose() * out.p + out.p * gii)).holds;
    for (std::size_t j = i + 1; j < a.size() && out.certified && !relaxed; ++j) {
      const Eigen::MatrixXd g = a[i] - b[i] * out.gains[j] + a[j] - b[j] * out.gains[i];
      out.certified =
          check_positive_definite(-(g.transpose() * out.p + out.p * g), -1e-9 * out.p.norm()).holds;
    }
  }
  return out;
}

}  // namespace

PdcResult pdc_synthesis(const std::vector<Eigen::MatrixXd>& a,
                        const std::vector<Eigen::MatrixXd>& b) {
  return pdc_core(a, b, false, 1);
}

PdcResult pdc_synthesis_relaxed(const std::vector<Eigen::MatrixXd>& a,
                                const std::vector<Eigen::MatrixXd>& b, int simultaneous_rules) {
  return pdc_core(a, b, true, simultaneous_rules);
}

RiccatiInequalityResult hinf_riccati_inequality(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                const Eigen::MatrixXd& c, double gamma,
                                                double margin) {
  const Eigen::Index n = a.rows(), m = b.cols();
  if (a.cols() != n || b.rows() != n || c.cols() != n)
    throw std::invalid_argument("H-infinity inequality: sizes");
  if (!(gamma > 0.0))
    throw std::invalid_argument("H-infinity inequality: gamma must be > 0");
  Problem problem;
  const Expression x = problem.symmetric(static_cast<int>(n), "X");
  problem.require_positive(x, margin, "X > 0");
  const Expression lmi = Expression::block({
      {a.transpose() * x + x * a + Expression(c.transpose() * c), x * b},
      {b.transpose() * x,
       Expression(Eigen::MatrixXd(-gamma * gamma * Eigen::MatrixXd::Identity(m, m)))},
  });
  problem.require_negative(lmi, margin, "Riccati inequality (Schur form)");
  RiccatiInequalityResult out;
  out.solution = problem.solve();
  out.feasible = out.solution.ok();
  if (out.feasible)
    out.x = value_of(x, out.solution);
  return out;
}

ObserverLmiResult observer_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                double decay_rate) {
  const Eigen::Index n = a.rows(), p = c.rows();
  if (a.cols() != n || c.cols() != n)
    throw std::invalid_argument("observer: A must be n x n and C p x n");
  Problem problem;
  const Expression pv = problem.symmetric(static_cast<int>(n), "P");
  const Expression y = problem.full(static_cast<int>(n), static_cast<int>(p), "Y");
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  problem.require_positive(pv - Expression(identity), 0.0, "P >= I");
  const Expression yc = y * c;
  problem.require_negative(a.transpose() * pv + pv * a - yc - yc.transpose() +
                               2.0 * decay_rate * pv + Expression(identity),
                           0.0, "observer error decay");
  problem.minimize(trace_of(pv));
  ObserverLmiResult out;
  out.solution = problem.solve();
  if (!out.solution.ok())
    return out;
  out.p = value_of(pv, out.solution);
  out.gain = out.p.ldlt().solve(value_of(y, out.solution));
  return out;
}

StateFeedbackLmiResult min_gain_state_feedback(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double decay_rate) {
  const Eigen::Index n = a.rows(), m = b.cols();
  if (n == 0 || a.cols() != n || b.rows() != n || m == 0)
    throw std::invalid_argument("state feedback: A must be n x n and B n x m");
  if (!(decay_rate > 0.0) || !std::isfinite(decay_rate))
    throw std::invalid_argument("state feedback: the decay rate must be finite and > 0");
  Problem problem;
  const Expression x = problem.symmetric(static_cast<int>(n), "X");
  const Expression mv = problem.full(static_cast<int>(m), static_cast<int>(n), "M");
  const Expression mu = problem.scalar("mu");
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  problem.require_positive(x - Expression(identity), 0.0, "X >= I");
  const Expression bm = b * mv;
  problem.require_negative(a * x + x * a.transpose() - bm - bm.transpose() + 2.0 * decay_rate * x,
                           0.0, "closed-loop decay");
  Expression mu_identity(Eigen::MatrixXd::Zero(m, m));
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(m, 1);
    unit(i, 0) = 1.0;
    mu_identity += unit * mu * unit.transpose();
  }
  problem.require_positive(Expression::block({{mu_identity, mv}, {mv.transpose(), x}}), 0.0,
                           "gain bound");
  problem.minimize(mu);
  StateFeedbackLmiResult out;
  SolveOptions options;
  options.accept_reduced_accuracy = true;
  out.solution = problem.solve(options);
  if (!out.solution.ok())
    return out;
  out.x = value_of(x, out.solution);
  out.gain_bound = value_of(mu, out.solution)(0, 0);
  // K = M X^{-1}, i.e. K^T = X^{-1} M^T (X >= I, so the solve is well conditioned).
  out.gain = out.x.ldlt().solve(value_of(mv, out.solution).transpose()).transpose();
  // Independent check in double arithmetic: P = X^{-1} must prove the decay rate for A - B K.
  // At the optimum the decay condition is active (the slowest mode decays at exactly alpha), so
  // the check allows the solver's accuracy: lambda_max of the symmetric part <= the verification
  // tolerance (1e-7) of its scale.
  const Eigen::MatrixXd closed = a - b * out.gain;
  const Eigen::MatrixXd p = out.x.ldlt().solve(identity);
  Eigen::MatrixXd lyap = closed.transpose() * p + p * closed + 2.0 * decay_rate * p;
  lyap = 0.5 * (lyap + lyap.transpose());
  const double scale = (closed.transpose() * p).norm() + decay_rate * p.norm();
  const double largest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lyap, Eigen::EigenvaluesOnly)
          .eigenvalues()
          .maxCoeff();
  out.certified = largest <= SolveOptions{}.verification_tolerance * scale;
  return out;
}

}  // namespace afc::lmi

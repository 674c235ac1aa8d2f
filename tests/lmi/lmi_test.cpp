#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../random_matrices.hpp"
#include "afc/design/hinf_norm.hpp"
#include "afc/lmi/control_lmis.hpp"
#include "afc/lmi/problem.hpp"

namespace afc::lmi {
namespace {

TEST(LmiAcceptance, MinTraceLyapunov) {
  // min tr P s.t. P >= I, A^T P + P A <= -I for A = [0 1; -2 -3]: P = [1.8 0.4; 0.4 1.2], tr 3.
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -2, -3).finished();
  const LyapunovLmiResult r = min_trace_lyapunov(a);
  ASSERT_TRUE(r.solution.ok()) << r.solution.reason;
  EXPECT_LT((r.p - (Eigen::Matrix2d() << 1.8, 0.4, 0.4, 1.2).finished()).cwiseAbs().maxCoeff(),
            1e-6);
  EXPECT_NEAR(r.solution.objective, 3.0, 1e-6);
  for (double e : r.solution.min_eigenvalues)
    EXPECT_GE(e, -1e-7);
  EXPECT_EQ(r.solution.duals.size(), 2u);
}

TEST(LmiAcceptance, BoundedRealLemmaEqualsTheHInfinityNorm) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 4, m = 1 + trial % 2, p = 1 + (trial / 2) % 2;
    const Eigen::MatrixXd a = test::random_hurwitz(n, rng, 0.5), b = test::random_matrix(n, m, rng),
                          c = test::random_matrix(p, n, rng),
                          d = test::random_matrix(p, m, rng, 0.2);
    const BoundedRealResult brl = bounded_real_gamma(a, b, c, d);
    ASSERT_TRUE(brl.solution.ok()) << brl.solution.reason;
    const design::HInfinityNormResult hinf = design::hinf_norm(a, b, c, d);
    ASSERT_TRUE(hinf.ok) << hinf.reason;
    EXPECT_NEAR(brl.gamma / hinf.norm, 1.0, 1e-6) << "trial " << trial;
  }
}

TEST(LmiAcceptance, PdcSynthesisOnATwoRuleModelIsCertified) {
  // Two linearisations of an inverted pendulum (near upright and near 60 degrees).
  const Eigen::Matrix2d a1 = (Eigen::Matrix2d() << 0, 1, 17.294, 0).finished();
  const Eigen::Matrix2d a2 = (Eigen::Matrix2d() << 0, 1, 9.365, 0).finished();
  const Eigen::Vector2d b1(0, -0.1765), b2(0, -0.0779);
  const PdcResult r = pdc_synthesis({a1, a2}, {b1, b2});
  ASSERT_TRUE(r.solution.ok()) << r.solution.reason;
  EXPECT_TRUE(r.certified);
  ASSERT_EQ(r.gains.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Matrix2d closed = (i == 0 ? a1 : a2) - (i == 0 ? b1 : b2) * r.gains[i];
    EXPECT_LT(Eigen::EigenSolver<Eigen::Matrix2d>(closed).eigenvalues().real().maxCoeff(), 0.0);
  }
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.p).eigenvalues().minCoeff(), 0.0);
}

TEST(LmiAcceptance, InfeasibleProblemsAreReportedAsInfeasible) {
  const LyapunovLmiResult unstable = min_trace_lyapunov(Eigen::Matrix2d::Identity());
  EXPECT_EQ(unstable.solution.status, SolveStatus::kInfeasible) << unstable.solution.reason;
  EXPECT_FALSE(unstable.solution.ok());
  // A stable A that is not 5-stable (eigenvalues -1, -2).
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -2, -3).finished();
  EXPECT_TRUE(min_trace_lyapunov(a, 0.5).solution.ok());
  EXPECT_EQ(min_trace_lyapunov(a, 5.0).solution.status, SolveStatus::kInfeasible);
  // T-S rules with no common P: one stable, one unstable.
  EXPECT_EQ(ts_quadratic_stability({a, Eigen::Matrix2d::Identity()}).solution.status,
            SolveStatus::kInfeasible);
  EXPECT_TRUE(ts_quadratic_stability({a, 2.0 * a}).solution.ok());
}

TEST(LmiSolver, PrintsNothingAndIgnoresAStrayParamFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("afc-lmi-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // A param.csdp asking for the most verbose log and one iteration: it must change nothing.
  std::ofstream(dir / "param.csdp")
      << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\npinftol=1.0e8\ndinftol=1.0e8\n"
         "maxiter=1\nminstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\n"
         "minstepd=1.0e-8\nusexzgap=1\ntweakgap=0\naffine=0\nprintlevel=3\n"
         "perturbobj=1\nfastmode=0\n";
  const auto previous = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  const std::string captured = (dir / "stdout.txt").string();
  std::fflush(stdout);
  const int saved = ::dup(1);
  const int file = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(file, 1);
  const LyapunovLmiResult r = min_trace_lyapunov((Eigen::Matrix2d() << 0, 1, -2, -3).finished());
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(file);
  ::close(saved);
  std::filesystem::current_path(previous);
  EXPECT_EQ(std::filesystem::file_size(captured), 0u);
  EXPECT_TRUE(r.solution.ok()) << r.solution.reason;  // maxiter = 1 would have failed
  std::filesystem::remove_all(dir);
}

TEST(LmiModel, ExpressionsAndSdpaExport) {
  Problem problem;
  const Expression p = problem.symmetric(2, "P");
  const Expression t = problem.scalar("t");
  EXPECT_EQ(problem.variable_count(), 4);
  Eigen::VectorXd y(4);
  y << 1, 2, 3, 4;  // P(0,0) = 1, P(0,1) = 2, P(1,1) = 3, t = 4
  EXPECT_EQ(p.evaluate(y), (Eigen::Matrix2d() << 1, 2, 2, 3).finished());
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -2, -3).finished();
  const Expression lyap = a.transpose() * p + p * a;
  EXPECT_LT((lyap.evaluate(y) - (a.transpose() * p.evaluate(y) + p.evaluate(y) * a)).norm(), 1e-15);
  const Expression big = Expression::block(
      {{p, Expression(Eigen::Vector2d(1, 0))}, {Expression(Eigen::RowVector2d(1, 0)), t}});
  EXPECT_EQ(big.rows(), 3);
  EXPECT_EQ(big.evaluate(y)(2, 2), 4.0);
  EXPECT_THROW(Expression::block({{p, t}}), std::invalid_argument);
  EXPECT_THROW(problem.require_positive(
                   Expression(Eigen::Matrix2d((Eigen::Matrix2d() << 1, 2, 0, 1).finished()))),
               std::invalid_argument);
  problem.require_positive(big, 0.0, "Schur");
  problem.require_positive(Expression(Eigen::Matrix2d::Identity()) - p, 0.0, "P <= I");
  problem.minimize(t);
  const std::string sdpa = problem.to_sdpa();
  std::istringstream lines(sdpa);
  std::string title, m, blocks, sizes, objective;
  std::getline(lines, title);
  std::getline(lines, m);
  std::getline(lines, blocks);
  std::getline(lines, sizes);
  std::getline(lines, objective);
  EXPECT_EQ(m, "4");
  EXPECT_EQ(blocks, "2");
  EXPECT_EQ(sizes, "3 2 ");
  EXPECT_EQ(objective, "0 0 0 1");
  // By the Schur complement t >= e1^T P^{-1} e1 >= 1 when P <= I, with equality exactly when
  // P11 = 1 and P12 = 0 (P22 is free in (0, 1]).
  const Solution s = problem.solve();
  ASSERT_TRUE(s.ok()) << s.reason;
  EXPECT_NEAR(s.objective, 1.0, 1e-6);
  EXPECT_NEAR(p.evaluate(s.y)(0, 0), 1.0, 1e-4);
  EXPECT_NEAR(p.evaluate(s.y)(0, 1), 0.0, 1e-4);
}

}  // namespace
}  // namespace afc::lmi

namespace afc::lmi {
namespace {

TEST(ControlLmis, ObserverGainPlacesTheErrorDynamics) {
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, 3, -1).finished();  // unstable
  const Eigen::RowVector2d c(1, 0);
  const ObserverLmiResult r = observer_gain(a, c, 1.0);
  ASSERT_TRUE(r.solution.ok()) << r.solution.reason;
  const Eigen::Matrix2d closed = a - r.gain * c;
  EXPECT_LT(Eigen::EigenSolver<Eigen::Matrix2d>(closed).eigenvalues().real().maxCoeff(),
            -1.0 + 1e-6);
}

TEST(ControlLmis, RelaxedPdcIsAtLeastAsFeasibleAsTheBasicConditions) {
  const Eigen::Matrix2d a1 = (Eigen::Matrix2d() << 0, 1, 17.294, 0).finished();
  const Eigen::Matrix2d a2 = (Eigen::Matrix2d() << 0, 1, 9.365, 0).finished();
  const Eigen::Vector2d b1(0, -0.1765), b2(0, -0.0779);
  const PdcResult r = pdc_synthesis_relaxed({a1, a2}, {b1, b2}, 2);
  ASSERT_TRUE(r.solution.ok()) << r.solution.reason;
  EXPECT_TRUE(r.certified);
  EXPECT_THROW(pdc_synthesis_relaxed({a1}, {b1}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace afc::lmi

namespace afc::lmi {
namespace {

TEST(ControlLmis, HInfinityRiccatiInequalityIsFeasibleExactlyAboveTheNorm) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::MatrixXd a = test::random_hurwitz(3, rng, 0.5), b = test::random_matrix(3, 1, rng),
                          c = test::random_matrix(1, 3, rng);
    const double norm = design::hinf_norm(a, b, c, Eigen::MatrixXd::Zero(1, 1)).norm;
    const RiccatiInequalityResult above = hinf_riccati_inequality(a, b, c, 1.05 * norm);
    EXPECT_TRUE(above.feasible) << above.solution.reason;
    if (above.feasible) {
      // The Riccati expression itself is negative definite at the returned X.
      const Eigen::MatrixXd x = above.x;
      const Eigen::MatrixXd r = a.transpose() * x + x * a +
                                x * b * b.transpose() * x / std::pow(1.05 * norm, 2) +
                                c.transpose() * c;
      EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r).eigenvalues().maxCoeff(), 0.0);
    }
    EXPECT_FALSE(hinf_riccati_inequality(a, b, c, 0.95 * norm).feasible);
  }
}

}  // namespace
}  // namespace afc::lmi

// The minimum-gain synthesis on a chain of integrators (the error dynamics every seed scheme
// shapes): the closed loop must be Hurwitz with the requested decay rate, checked here with the
// eigenvalues, independently of the LMI's own certificate.
TEST(ControlLmis, MinimumGainStateFeedbackGuaranteesTheDecayRate) {
  for (int n : {1, 2, 3, 4}) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i + 1 < n; ++i)
      a(i, i + 1) = 1.0;
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 1);
    b(n - 1, 0) = 1.0;
    for (double alpha : {0.5, 1.0}) {
      const afc::lmi::StateFeedbackLmiResult r = afc::lmi::min_gain_state_feedback(a, b, alpha);
      ASSERT_TRUE(r.solution.ok()) << r.solution.reason;
      EXPECT_TRUE(r.certified);
      const Eigen::MatrixXd closed = a - b * r.gain;
      const double abscissa = closed.eigenvalues().real().maxCoeff();
      EXPECT_LE(abscissa, -alpha + 1e-6) << "n = " << n << ", alpha = " << alpha;
      EXPECT_LE(r.gain.squaredNorm(), r.gain_bound * (1.0 + 1e-6));
    }
  }
  // (A, B) with an unstable mode that B cannot reach: no feedback can stabilise it.
  const Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  const Eigen::MatrixXd b = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  EXPECT_FALSE(afc::lmi::min_gain_state_feedback(a, b, 0.5).solution.ok());
  EXPECT_THROW(afc::lmi::min_gain_state_feedback(a, b, 0.0), std::invalid_argument);
  EXPECT_THROW(afc::lmi::min_gain_state_feedback(a, Eigen::MatrixXd::Zero(3, 1), 1.0),
               std::invalid_argument);
}

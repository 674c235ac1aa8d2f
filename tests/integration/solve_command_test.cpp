// afc solve: solutions as JSON, clean errors for bad problems (exit 2) and for equations with no
// (stabilising) solution (exit 1).
#include "solve_command.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace afc::cli {
namespace {

struct Outcome {
  int code;
  std::string out, err;
};

Outcome solve(const std::string& kind, const std::string& problem) {
  test::ScratchDir dir("solve");
  const auto path = (dir.path() / "problem.json").string();
  test::write_text(path, problem);
  std::ostringstream out, err;
  const int code = run_solve(kind, path, out, err);
  std::string e = err.str();
  const std::string prefix = "error: " + path + ": ";
  if (e.rfind(prefix, 0) == 0)
    e = e.substr(prefix.size());  // keep only "FIELD: reason"
  return {code, out.str(), e};
}

Eigen::MatrixXd matrix_of(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[0].size(); ++j)
      m(i, j) = rows[i][j].get<double>();
  return m;
}

TEST(SolveCommand, SolvesEachEquation) {
  const Outcome lyap = solve("lyap", R"({"A": [[0, 1], [-100, -20]], "Q": [[1, 0], [0, 1]]})");
  ASSERT_EQ(lyap.code, 0) << lyap.err;
  const nlohmann::json l = nlohmann::json::parse(lyap.out);
  EXPECT_EQ(l["status"], "ok");
  EXPECT_LT(
      (matrix_of(l["X"]) - (Eigen::Matrix2d() << 2.625, 0.005, 0.005, 0.02525).finished()).norm(),
      1e-14);
  EXPECT_LT(l["relative_residual"].get<double>(), 1e-15);

  const Outcome dlyap = solve("dlyap", R"({"A": [[0.5]], "Q": [[3]]})");
  ASSERT_EQ(dlyap.code, 0) << dlyap.err;
  EXPECT_NEAR(nlohmann::json::parse(dlyap.out)["X"][0][0].get<double>(), 4.0,
              1e-15);  // 3 / (1 - 0.25)
  // The separation of a 1 x 1 operator is its modulus: |0.5^2 - 1|.
  EXPECT_NEAR(nlohmann::json::parse(dlyap.out)["separation"].get<double>(), 0.75, 1e-15);

  const Outcome care =
      solve("care",
            R"({"A": [[0, 1], [-100, -20]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})");
  ASSERT_EQ(care.code, 0) << care.err;
  EXPECT_NEAR(nlohmann::json::parse(care.out)["X"][0][0].get<double>(), 2.62353115, 5e-9);

  const Outcome care_g =
      solve("care", R"({"A": [[1]], "G": [[1]], "Q": [[3]]})");  // 2x - x^2 + 3 = 0
  ASSERT_EQ(care_g.code, 0) << care_g.err;
  EXPECT_NEAR(nlohmann::json::parse(care_g.out)["X"][0][0].get<double>(), 3.0, 1e-14);
  // Closed loop 1 - 1 * 3 = -2: the operator d -> -4 d.
  EXPECT_NEAR(nlohmann::json::parse(care_g.out)["separation"].get<double>(), 4.0, 1e-13);

  const Outcome dare = solve("dare", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]]})");
  ASSERT_EQ(dare.code, 0) << dare.err;  // x^2 - x - 1 = 0: the golden ratio
  EXPECT_NEAR(nlohmann::json::parse(dare.out)["X"][0][0].get<double>(), (1 + std::sqrt(5.0)) / 2,
              1e-14);
  // Closed loop 1 / (1 + x) with x the golden ratio: the operator d -> (lambda^2 - 1) d.
  const double lambda = 1.0 / (1.0 + (1 + std::sqrt(5.0)) / 2);
  EXPECT_NEAR(nlohmann::json::parse(dare.out)["separation"].get<double>(), 1.0 - lambda * lambda,
              1e-13);
}

TEST(SolveCommand, ReportsTheMethodAndAnyFallback) {
  const nlohmann::json lyap = nlohmann::json::parse(
      solve("lyap", R"({"A": [[0, 1], [-100, -20]], "Q": [[1, 0], [0, 1]]})").out);
  EXPECT_EQ(lyap["method"], "bartels-stewart");
  EXPECT_TRUE(lyap["fallback"].is_null());

  // The CARE's method names the Newton refinement exactly when steps were kept.
  const nlohmann::json care = nlohmann::json::parse(
      solve("care",
            R"({"A": [[0, 1], [-100, -20]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})")
          .out);
  EXPECT_EQ(care["method"], care["newton_steps"].get<int>() > 0 ? "schur+newton" : "schur");
  EXPECT_FALSE(care.contains("doubling_steps"));
  EXPECT_FALSE(care.contains("sign_iterations"));
  EXPECT_GT(care["basis_rcond"].get<double>(), 0.0);
  EXPECT_LE(care["basis_rcond"].get<double>(), 1.0);

  // Above n = 16 the matrix sign function (its Newton step is kept only if it lowers the
  // residual): 17 decoupled integrators x' = u with Q = R = 1, whose X is the identity
  // (2 x 0 - x^2 + 1 = 0).
  std::string a = "[", identity = "[";
  for (int i = 0; i < 17; ++i) {
    std::string zero_row = "[", unit_row = "[";
    for (int j = 0; j < 17; ++j) {
      zero_row += std::string(j ? "," : "") + "0";
      unit_row += std::string(j ? "," : "") + (i == j ? "1" : "0");
    }
    a += std::string(i ? "," : "") + zero_row + "]";
    identity += std::string(i ? "," : "") + unit_row + "]";
  }
  a += "]";
  identity += "]";
  const Outcome large =
      solve("care", "{\"A\": " + a + ", \"G\": " + identity + ", \"Q\": " + identity + "}");
  ASSERT_EQ(large.code, 0) << large.err;
  const nlohmann::json sign = nlohmann::json::parse(large.out);
  EXPECT_EQ(sign["method"], sign["newton_steps"].get<int>() > 0 ? "sign+newton" : "sign");
  EXPECT_GT(sign["sign_iterations"].get<int>(), 0);
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j < 17; ++j)
      EXPECT_NEAR(sign["X"][i][j].get<double>(), i == j ? 1.0 : 0.0, 1e-14) << i << "," << j;
  EXPECT_NEAR(sign["closed_loop_abscissa"].get<double>(), -1.0, 1e-12);
  EXPECT_NEAR(sign["separation"].get<double>(), 2.0, 1e-12);  // closed loop -I: d -> -2 d

  // x^2 - x - 1 = 0 by doubling (A = B = Q = R = 1).
  const nlohmann::json dare = nlohmann::json::parse(
      solve("dare", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]]})").out);
  EXPECT_EQ(dare["method"], dare["newton_steps"].get<int>() > 0 ? "doubling+newton" : "doubling");
  EXPECT_GT(dare["doubling_steps"].get<int>(), 0);
  EXPECT_FALSE(dare.contains("basis_rcond"));  // doubling forms no basis
  EXPECT_TRUE(dare["fallback"].is_null());

  // A = 3, B = R = 1, Q = -1: W_0 = I + G Q = 0, so doubling stops at its first step and QZ
  // solves 8 x - 1 - 9 x^2 / (1 + x) = 0, i.e. x^2 - 7 x + 1 = 0; the stabilising root is
  // (7 + 3 sqrt 5) / 2 (closed loop 3 / (1 + x) = 0.38; the other root gives 2.6).
  const Outcome fallback = solve("dare", R"({"A": [[3]], "B": [[1]], "Q": [[-1]], "R": [[1]]})");
  ASSERT_EQ(fallback.code, 0) << fallback.err;
  const nlohmann::json qz = nlohmann::json::parse(fallback.out);
  EXPECT_EQ(qz["method"].get<std::string>().substr(0, 2), "qz");
  EXPECT_EQ(qz["doubling_steps"], 1);
  EXPECT_NE(qz["fallback"].get<std::string>().find("singular"), std::string::npos) << qz;
  EXPECT_NEAR(qz["X"][0][0].get<double>(), (7 + 3 * std::sqrt(5.0)) / 2, 1e-13);
  EXPECT_NEAR(qz["closed_loop_abscissa"].get<double>(), 3 / (1 + (7 + 3 * std::sqrt(5.0)) / 2),
              1e-13);
}

TEST(SolveCommand, BadInputsAreReportedWithTheField) {
  const struct {
    const char* kind;
    const char* problem;
    const char* message;
  } cases[] = {
      {"lyap", R"({"A": [[0, 1]], "Q": [[1]]})", "A: must be square (got 1x2)"},
      {"lyap", R"({"A": [[-1, 0], [0, -1]], "Q": [[1]]})", "Q: expected 2 rows, got 1"},
      {"lyap", R"({"A": [[-1, 0], [0]], "Q": [[1, 0], [0, 1]]})",
       "A[1]: expected 2 columns like row 0"},
      {"lyap", R"({"A": [["NaN"]], "Q": [[1]]})", "A[0][0]: expected a number, got a string"},
      {"lyap", R"({"A": [[-1]], "Q": [[1]], "B": [[1]]})", "B: unknown key"},
      {"lyap", R"({"A": [[-1, 0], [0, -1]], "Q": [[1, 2], [0, 1]]})", "Q: must be symmetric"},
      {"care", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[-1]]})",
       "R: must be positive definite"},
      {"care", R"({"A": [[1]], "B": [[1, 2]], "Q": [[1]], "R": [[1]]})",
       "R: expected 2 rows, got 1"},
      {"dare", R"({"A": [[1]], "Q": [[1]], "R": [[1]]})", "B: missing"},
      {"lyap", R"({"A": [[1]], )", "not valid JSON"},
      {"eig", R"({})", "unknown equation 'eig'"},
  };
  for (const auto& c : cases) {
    const Outcome o = solve(c.kind, c.problem);
    EXPECT_EQ(o.code, 2) << c.problem;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << c.problem << " -> " << o.err;
    EXPECT_TRUE(o.out.empty());
  }
}

TEST(SolveCommand, NoSolutionIsAFailureWithTheReason) {
  const Outcome saddle = solve("lyap", R"({"A": [[1, 0], [0, -1]], "Q": [[1, 0], [0, 1]]})");
  EXPECT_EQ(saddle.code, 1);
  EXPECT_NE(saddle.err.find("no solution: A has eigenvalues with lambda_i + lambda_j ~ 0"),
            std::string::npos)
      << saddle.err;
  const Outcome unreachable = solve(
      "care", R"({"A": [[0, 1], [-1, 0]], "B": [[0], [0]], "Q": [[0, 0], [0, 0]], "R": [[1]]})");
  EXPECT_EQ(unreachable.code, 1);
  EXPECT_NE(unreachable.err.find("no solution:"), std::string::npos) << unreachable.err;
}

TEST(SolveCommand, BinaryExitCodes) {
  test::ScratchDir dir("solve-binary");
  const auto path = (dir.path() / "p.json").string();
  test::write_text(path, R"({"A": [[-2]], "Q": [[4]]})");
  const test::CommandResult ok = test::run_afc("solve lyap '" + path + "'", dir);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_NEAR(nlohmann::json::parse(ok.out)["X"][0][0].get<double>(), 1.0, 1e-15);
  test::write_text(path, R"({"A": [[-2]]})");
  const test::CommandResult bad = test::run_afc("solve lyap '" + path + "'", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "error: " + path + ": Q: missing\n");
}

}  // namespace
}  // namespace afc::cli

// `afc export --format cpp-header`: the generated header, compiled on its own against the
// header-only runtime, gives bit-identical outputs to the controller loaded from the file, for
// every registered scheme.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "afc/examples/paper_parameters.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/runtime/controller.hpp"
#include "afc/runtime/math/companion.hpp"
#include "commands.hpp"
#include "header_export_driver.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

// The same deterministic input sequence in the test and in the generated program.
const char* kLoop = R"(
  for (int k = 0; k < 3000; ++k) {
    const double x[2] = {0.1 * std::sin(0.01 * k), 0.05 * std::cos(0.013 * k)};
    const double r[3] = {0.05 * std::sin(0.02 * k), 0.001 * std::cos(0.02 * k), -2e-5 * std::sin(0.02 * k)};
    std::printf("%a\n", controller.step(x, r));
  }
)";

std::string run_loop(runtime::GpRobustFnnController<double>& controller) {
  std::ostringstream out;
  for (int k = 0; k < 3000; ++k) {
    const double x[2] = {0.1 * std::sin(0.01 * k), 0.05 * std::cos(0.013 * k)};
    const double r[3] = {0.05 * std::sin(0.02 * k), 0.001 * std::cos(0.02 * k),
                         -2e-5 * std::sin(0.02 * k)};
    char line[64];
    std::snprintf(line, sizeof line, "%a\n", controller.step(x, r));
    out << line;
  }
  return out.str();
}

TEST(HeaderExport, GeneratedHeaderIsBitIdenticalToTheFile) {
  test::ScratchDir dir("header");
  std::ostringstream log;
  const TuneRun run =
      tune_to_directory(test::source_path("tests/data/quick_tune.yaml"), dir.path().string(), log);
  const std::string header = (dir.path() / "controller.hpp").string();
  const test::CommandResult exported =
      test::run_afc("export '" + run.params_path +
                        "' --format cpp-header --name tuned_pendulum --out '" + header + "'",
                    dir);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;

  const std::string program = (dir.path() / "embed.cpp").string();
  test::write_text(
      program,
      std::string("#include <cmath>\n#include <cstdio>\n#include \"controller.hpp\"\nint main() {\n"
                  "  afc::runtime::GpRobustFnnController<double> controller(tuned_pendulum());\n") +
          kLoop + "  return 0;\n}\n");
  const std::string binary = (dir.path() / "embed").string();
  const std::string compile = std::string("'") + AFC_CXX_COMPILER + "' -std=c++17 -O2 -isystem '" +
                              AFC_EIGEN_INCLUDE + "' -I'" + AFC_SOURCE_DIR + "/runtime/include' '" +
                              program + "' -o '" + binary + "' 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << compile;
  const std::string output = (dir.path() / "embed.txt").string();
  ASSERT_EQ(std::system(("'" + binary + "' > '" + output + "'").c_str()), 0);

  runtime::GpRobustFnnController<double> loaded(
      io::parameters<runtime::GpRobustFnnParams>(io::load_frozen_file(run.params_path)));
  const std::string expected = run_loop(loaded);
  EXPECT_EQ(test::read_text(output), expected);
  EXPECT_GT(expected.size(), 3000u);

  const test::CommandResult bad =
      test::run_afc("export '" + run.params_path + "' --format yaml", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--format: unknown format 'yaml'"), std::string::npos) << bad.err;
}

// A certified gp_robust_fnn file from the seed-000 parameters (io::freeze covers the other schemes;
// this one's certificate normally comes from the design layer). Fixed nominal point and an output
// limit, so the members written only in those cases are exported too.
io::FrozenFile gp_robust_fnn_file() {
  runtime::GpRobustFnnParams p = examples::seed000_smooth_params();
  p.nominal_point = runtime::NominalPoint::kFixed;
  p.fixed_x0 = Eigen::Vector2d(0.01, -0.02);
  p.fixed_u0 = 0.5;
  p.output_limit = 40.0;
  io::Certificate c;
  c.relative_residual = io::lyapunov_relative_residual(p.kappa, p.lyapunov_p, p.lyapunov_q);
  c.p_min_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.lyapunov_p).eigenvalues().minCoeff();
  c.q_min_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.lyapunov_q).eigenvalues().minCoeff();
  c.lambda_max_real_part = io::spectral_abscissa(runtime::companion_matrix(p.kappa));
  io::FrozenFile f;
  f.scheme = "gp_robust_fnn";
  f.controller = p;
  f.certificate = c;
  return f;
}

struct SchemeCase {
  io::FrozenFile file;
  const char* controller;  ///< the scheme's class, as the generated program constructs it
  bool siso;               ///< step(x, r) returns u instead of writing it
};

std::vector<SchemeCase> scheme_cases() {
  runtime::ObserverIt2FnnParams observer = examples::seed001_example2_params();
  observer.smoothing = 0.05;
  observer.output_limit = 60.0;
  runtime::HybridPetriFnnParams petri = examples::seed002_case1_params(0.3);
  petri.normalisation = runtime::UnfiredRuleNormalisation::kMaskedFullDenominator;
  petri.output_limit = 80.0;
  runtime::HInfinityTrackingParams hinf = examples::seed003_params(0.5, 1e-3);
  hinf.fuzzy_neural = examples::seed003_fuzzy_neural(runtime::FuzzyNeuralLaw::kComposite);
  return {
      {gp_robust_fnn_file(), "afc::runtime::GpRobustFnnController<double>", true},
      {io::freeze(examples::seed004_params(150.0)),
       "afc::runtime::MimoRegularisedFuzzyController<double>", false},
      {io::freeze(observer, Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity()),
       "afc::runtime::ObserverIt2FnnController<double>", false},
      {io::freeze(petri), "afc::runtime::HybridPetriFnnController<double>", false},
      {io::freeze(hinf), "afc::runtime::HInfinityTrackingController", false},
  };
}

constexpr int kSchemeSteps = 2000;

// "" when the texts are equal, else the first line where they differ (not two 2000-line dumps).
std::string first_difference(const std::string& actual, const std::string& expected) {
  std::istringstream a(actual), e(expected);
  std::string la, le;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_e = static_cast<bool>(std::getline(e, le));
    if (!more_a && !more_e)
      return "";
    if (more_a != more_e || la != le) {
      return "line " + std::to_string(line) + ": header-built '" + (more_a ? la : "<end>") +
             "', file-loaded '" + (more_e ? le : "<end>") + "'";
    }
  }
}

// One program includes the five generated headers (one compile for all), steps each header-built
// controller over the driver's inputs and writes its outputs to DIR/<scheme>.txt; the test steps
// the controller loaded from the same file (the registry, io::make_controller) and compares.
TEST(HeaderExport, EverySchemesHeaderIsBitIdenticalToItsFile) {
  test::ScratchDir dir("header-schemes");
  const std::vector<SchemeCase> cases = scheme_cases();
  std::ostringstream program;
  program << "#include <cstdio>\n#include <string>\n\n#include \"" << AFC_SOURCE_DIR
          << "/tests/integration/header_export_driver.hpp\"\n";
  for (const SchemeCase& c : cases)
    program << "#include \"" << c.file.scheme << ".hpp\"\n";
  program << "\nint main(int argc, char** argv) {\n  if (argc != 2)\n    return 2;\n";
  std::set<std::string> schemes;
  for (const SchemeCase& c : cases) {
    const std::string& scheme = c.file.scheme;
    schemes.insert(scheme);
    const std::string params = (dir.path() / (scheme + ".afc.json")).string();
    const std::string header = (dir.path() / (scheme + ".hpp")).string();
    io::save_frozen_file(params, c.file);
    const test::CommandResult exported =
        test::run_afc("export '" + params + "' --format cpp-header --name hx_" + scheme +
                          " --out '" + header + "'",
                      dir);
    ASSERT_EQ(exported.exit_code, 0) << scheme << ": " << exported.err;

    // Self-contained: <limits> and the scheme's own runtime header, nothing else.
    std::istringstream lines(test::read_text(header));
    std::vector<std::string> includes;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("#include", 0) == 0)
        includes.push_back(line);
    }
    const std::vector<std::string> expected_includes = {
        "#include <limits>", "#include \"afc/runtime/schemes/" + scheme + ".hpp\""};
    EXPECT_EQ(includes, expected_includes) << scheme;

    const runtime::ControllerShape shape = io::make_controller(c.file).shape();
    program << "  {\n    " << c.controller << " c(hx_" << scheme << "());\n"
            << "    const std::string text = afc_header_export::drive(\n"
            << "        [&](const double* x, const double* r, double* u) { "
            << (c.siso ? "u[0] = c.step(x, r);" : "c.step(x, r, u);") << " },\n        "
            << shape.states << ", " << shape.references << ", " << shape.inputs << ", "
            << kSchemeSteps << ");\n"
            << "    std::FILE* out = std::fopen((std::string(argv[1]) + \"/" << scheme
            << ".txt\").c_str(), \"w\");\n"
            << "    if (!out || std::fputs(text.c_str(), out) < 0 || std::fclose(out) != 0)\n"
            << "      return 1;\n  }\n";
  }
  program << "  return 0;\n}\n";
  EXPECT_EQ(schemes.size(), std::size(io::kSchemeNames));  // every registered scheme

  const std::string source = (dir.path() / "embed_all.cpp").string();
  test::write_text(source, program.str());
  const std::string binary = (dir.path() / "embed_all").string();
  const std::string compile = std::string("'") + AFC_CXX_COMPILER +
                              "' -std=c++17 -O2 -Wall -Wextra -Wpedantic -Werror -isystem '" +
                              AFC_EIGEN_INCLUDE + "' -I'" + AFC_SOURCE_DIR + "/runtime/include' '" +
                              source + "' -o '" + binary + "' 2>&1";
  ASSERT_EQ(std::system(compile.c_str()), 0) << compile;
  ASSERT_EQ(std::system(("'" + binary + "' '" + dir.path().string() + "'").c_str()), 0);

  for (const SchemeCase& c : cases) {
    const std::string& scheme = c.file.scheme;
    runtime::Controller loaded =
        io::make_controller(io::load_frozen_file((dir.path() / (scheme + ".afc.json")).string()));
    const runtime::ControllerShape shape = loaded.shape();
    const std::string expected = afc_header_export::drive(
        [&](const double* x, const double* r, double* u) { loaded.step(x, r, u); }, shape.states,
        shape.references, shape.inputs, kSchemeSteps);
    EXPECT_EQ(first_difference(test::read_text(dir.path() / (scheme + ".txt")), expected), "")
        << scheme;
    // The comparison is not vacuous: the outputs keep changing.
    std::istringstream lines(expected);
    std::set<std::string> distinct;
    for (std::string line; std::getline(lines, line);)
      distinct.insert(line);
    EXPECT_GT(distinct.size(), 500u) << scheme;
  }
}

}  // namespace
}  // namespace afc::cli

// `afc export --format cpp-header`: the generated header, compiled on its own against the
// header-only runtime, gives bit-identical outputs to the controller loaded from the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "afc/io/frozen_file.hpp"
#include "commands.hpp"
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

}  // namespace
}  // namespace afc::cli

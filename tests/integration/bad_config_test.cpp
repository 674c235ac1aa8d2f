// A bad config gets "error: FILE:LINE:COLUMN: FIELD: reason" (the place where the field at fault
// is written), exit code 2, and no output files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <utility>

#include "test_support.hpp"

namespace afc::test {
namespace {

struct BadCase {
  const char* name;
  const char* find;     // text of the good config to replace
  const char* replace;  // its replacement
  const char* message;  // expected after "error: FILE:LINE:COLUMN: "
  const char* where;    // text of the bad config at whose start the field at fault is written
};

const BadCase kCases[] = {
    {"missing_field", "    learning_rate: 10.0\n", "",
     "controller.adaptation.learning_rate: missing", "adaptation:"},
    {"ill_typed", "learning_rate: 10.0", "learning_rate: fast",
     "controller.adaptation.learning_rate: expected a number, got a string", "learning_rate: fast"},
    {"quoted_number", "learning_rate: 10.0", "learning_rate: \"10\"",
     "controller.adaptation.learning_rate: expected a number, got a string",
     "learning_rate: \"10\""},
    {"unknown_key", "    zeta: 2.0\n", "    zeta: 2.0\n    zetta: 1.0\n",
     "controller.adaptation.zetta: unknown key", "zetta"},
    {"zeta_range", "zeta: 2.0", "zeta: 2.5", "controller.adaptation.zeta: must lie in [1, 2]",
     "zeta: 2.5"},
    {"negative_width", "sets: 5}   # x_02", "sets: 5, width: -1.0}",
     "controller.memberships.inputs[1].width: must be > 0, got -1", "width: -1.0"},
    {"wrong_size", "radii: [30.0, 30.0, 30.0, 15.0]", "radii: [30.0, 15.0]",
     "controller.adaptation.radii: expected 4 numbers, got 2", "radii:"},
    {"bad_algorithm", "algorithm: LN_BOBYQA", "algorithm: LD_LBFGS",
     "tuning.algorithm: 'LD_LBFGS' is not a derivative-free NLopt algorithm", "algorithm:"},
    {"misspelt_algorithm", "algorithm: LN_BOBYQA", "algorithm: ln_bobyq",
     "tuning.algorithm: 'ln_bobyq' is not a derivative-free NLopt algorithm, ipopt, ipopt_fd or "
     "ceres_lm (closest: LN_BOBYQA, ",
     "algorithm:"},
    {"start_outside_bounds", "{name: learning_rate, min: 1.0,", "{name: learning_rate, min: 11.0,",
     "tuning.parameters[2]: the controller's value of learning_rate lies outside [min, max]",
     "{name: learning_rate, min: 11.0,"},
    {"sample_time", "plant_step: 1.0e-4", "plant_step: 3.0e-5",
     "controller.sample_time: must be an integer multiple of plant_step", "sample_time:"},
    {"not_hurwitz_q", "lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]",
     "lyapunov_q: [[10.0, 0.0], [0.0, -1.0]]", "controller.lyapunov_q: smallest eigenvalue",
     "lyapunov_q:"},
    {"radius_element", "radii: [30.0, 30.0, 30.0, 15.0]", "radii: [30.0, 30.0, 30.0, -15.0]",
     "controller.adaptation.radii[3]: must be > 0", "-15.0"},
    {"missing_section_key", "  plant_step: 1.0e-4\n", "", "scenario.plant_step: missing",
     "scenario:"},
};

// The 1-based line and column where `anchor` (which must occur once) starts in `text`.
std::pair<int, int> place_of(const std::string& text, const std::string& anchor) {
  const std::size_t at = text.find(anchor);
  EXPECT_NE(at, std::string::npos) << anchor;
  EXPECT_EQ(text.find(anchor, at + 1), std::string::npos) << "not unique: " << anchor;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t line_start = text.rfind('\n', at);
  const int column =
      static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return {line, column};
}

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, FailsCleanlyWithNoOutput) {
  const BadCase& c = GetParam();
  ScratchDir dir(c.name);
  std::string text = read_text(source_path("tests/data/quick_tune.yaml"));
  const std::size_t at = text.find(c.find);
  ASSERT_NE(at, std::string::npos) << "the test's anchor text is gone: " << c.find;
  text.replace(at, std::string(c.find).size(), c.replace);
  const auto config = dir.path() / "tune.yaml";
  write_text(config, text);
  const auto out = dir.path() / "out";

  const CommandResult r =
      run_afc("tune '" + config.string() + "' --out '" + out.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto [line, column] = place_of(text, c.where);
  const std::string prefix = "error: " + config.string() + ":" + std::to_string(line) + ":" +
                             std::to_string(column) + ": ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "output written for a bad config";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadConfig, ::testing::ValuesIn(kCases),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

// A YAML syntax error names the line and column where the parser stopped: with the '[' of
// initial_state left open, the next line's key "reference:" cannot be inside the flow sequence.
TEST(BadConfigFile, YamlSyntaxErrorNamesLineAndColumn) {
  ScratchDir dir("yaml-syntax");
  std::string text = read_text(source_path("tests/data/quick_tune.yaml"));
  const std::string find = "initial_state: [0.10471975511965977, 0.0]";
  ASSERT_NE(text.find(find), std::string::npos);
  text.replace(text.find(find), find.size(), "initial_state: [0.10471975511965977, 0.0");
  const auto config = dir.path() / "tune.yaml";
  write_text(config, text);
  const CommandResult r =
      run_afc("tune '" + config.string() + "' --out '" + (dir.path() / "out").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto [open_line, open_column] = place_of(text, "initial_state: [");
  const auto [line, column] = place_of(text, "reference: {");
  EXPECT_EQ(line, open_line + 1);
  const std::string expected = "error: " + config.string() + ":" + std::to_string(line) + ":" +
                               std::to_string(column) + ": end of sequence flow not found";
  EXPECT_EQ(r.err.rfind(expected, 0), 0u) << r.err;
  (void)open_column;
}

TEST(BadConfigFile, MissingFileIsReported) {
  ScratchDir dir("missing");
  const CommandResult r = run_afc("tune '" + (dir.path() / "nope.yaml").string() + "' --out '" +
                                      (dir.path() / "out").string() + "'",
                                  dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.yaml: cannot open for reading"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

// An --out that is an existing regular file is refused before any tuning, and the file is kept.
TEST(BadConfigFile, OutputPathThatIsAFileIsRefusedFirst) {
  ScratchDir dir("out-is-file");
  const auto out = dir.path() / "afile";
  write_text(out, "keep me\n");
  const CommandResult r = run_afc("tune '" + std::string(AFC_SOURCE_DIR) +
                                      "/tests/data/quick_tune.yaml' --out '" + out.string() + "'",
                                  dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("afile: --out: exists and is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("afc tune:"), std::string::npos) << "the tuning ran first";
  EXPECT_EQ(read_text(out), "keep me\n");
}

}  // namespace
}  // namespace afc::test

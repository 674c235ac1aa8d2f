// Every subcommand's --help explains itself with an example, and afc list shows the registries.
#include <gtest/gtest.h>

#include "afc/examples/tuning_targets.hpp"
#include "afc/tuning/algorithms.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "test_support.hpp"

namespace afc::test {
namespace {

class SubcommandHelp : public ::testing::TestWithParam<const char*> {};

TEST_P(SubcommandHelp, ExitsZeroWithAnExample) {
  ScratchDir dir(std::string("help-") + GetParam());
  const CommandResult r = run_afc(std::string(GetParam()) + " --help", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Example"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Exit code"), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(AllSubcommands, SubcommandHelp,
                         ::testing::Values("tune", "simulate", "solve", "verify", "export",
                                           "reproduce", "list", "design", "report"));

TEST(AfcCommandLine, UnknownSubcommandIsBadInput) {
  ScratchDir dir("help-unknown");
  EXPECT_EQ(run_afc("frobnicate", dir).exit_code, 2);
  EXPECT_EQ(run_afc("", dir).exit_code, 2);
}

// afc list takes the optimisers from the tuning layer's registry and the seed examples from the
// examples registry: every name either accepts is shown.
TEST(AfcList, ShowsEveryRegisteredOptimiserAndExample) {
  ScratchDir dir("list");
  const CommandResult r = run_afc("list", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<tuning::TuningAlgorithm> algorithms = tuning::tuning_algorithms();
  EXPECT_GT(algorithms.size(), 10u);
  for (const tuning::TuningAlgorithm& a : algorithms) {
    EXPECT_TRUE(tuning::is_tuning_algorithm(a.name)) << a.name;
    EXPECT_NE(r.out.find(" " + a.name + " "), std::string::npos) << a.name;
  }
  for (const char* name : {"ipopt", "ipopt_fd", "ceres_lm", "LN_BOBYQA"})
    EXPECT_NE(r.out.find(std::string(" ") + name + " "), std::string::npos) << name;
  for (const examples::TuningExample& example : examples::tuning_examples()) {
    EXPECT_NE(r.out.find(example.name), std::string::npos) << example.name;
    for (const tuning::TunableParameter& p : example.make_target()->parameters())
      EXPECT_NE(r.out.find(p.name), std::string::npos) << example.name << " " << p.name;
  }
  for (const std::string& name : tuning::tunable_names())
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

// The refusal of an unknown algorithm offers registered names only, nearest first: every
// registered name with its last character dropped (edit distance 1) is answered with that name.
TEST(UnknownAlgorithm, OffersTheClosestRegisteredNames) {
  for (const tuning::TuningAlgorithm& a : tuning::tuning_algorithms()) {
    const std::string typo = a.name.substr(0, a.name.size() - 1);
    if (tuning::is_tuning_algorithm(typo))
      continue;  // a registered name in its own right: accepted, not refused
    const std::string reason = tuning::unknown_algorithm_reason(typo, false);
    const std::size_t open = reason.find("(closest: "), close = reason.find("; see afc list)");
    ASSERT_NE(open, std::string::npos) << reason;
    ASSERT_NE(close, std::string::npos) << reason;
    const std::string offered = reason.substr(open + 10, close - open - 10);
    EXPECT_NE((", " + offered + ", ").find(", " + a.name + ", "), std::string::npos) << reason;
    std::size_t names = 1;
    for (std::size_t at = 0; (at = offered.find(", ", at)) != std::string::npos; at += 2)
      ++names;
    EXPECT_EQ(names, 3u) << reason;
  }
  // Case is ignored when ranking; afc-tune configs are offered the gradient back ends too.
  EXPECT_NE(tuning::unknown_algorithm_reason("IPOPT_FDD", false).find("(closest: ipopt_fd, "),
            std::string::npos);
  // The stages of the seed examples' tune files run NLopt only: no gradient back end offered.
  const std::string stage = tuning::unknown_algorithm_reason("ipopt_fdd", true);
  EXPECT_EQ(stage.find("ipopt", stage.find("(closest: ")), std::string::npos) << stage;
}

}  // namespace
}  // namespace afc::test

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

}  // namespace
}  // namespace afc::test

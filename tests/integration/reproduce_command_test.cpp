// `afc reproduce`: every example folder's config runs, writes its traces, findings and figures;
// bad configs fail with the field and leave nothing behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

namespace afc::test {
namespace {

namespace fs = std::filesystem;

bool is_png(const fs::path& p) {
  const std::string bytes = read_text(p);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(ReproduceCommand, EveryExampleFolderRunsAndWritesItsFigures) {
  int folders = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(AFC_SOURCE_DIR) / "examples")) {
    const fs::path config = entry.path() / "reproduce.yaml";
    if (!fs::exists(config))
      continue;
    ++folders;
    ScratchDir scratch("reproduce-" + entry.path().filename().string());
    const fs::path out = scratch.path() / "out";
    const CommandResult r = run_afc(
        "reproduce '" + config.string() + "' --out '" + out.string() + "' --plots", scratch);
    EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.err;
    ASSERT_TRUE(fs::exists(out / "findings.json")) << config;
    const auto findings = nlohmann::json::parse(read_text(out / "findings.json"));
    EXPECT_FALSE(findings.at("findings").empty()) << config;
    ASSERT_FALSE(findings.at("runs").empty());
    for (const auto& run : findings.at("runs"))
      EXPECT_TRUE(fs::exists(out / run.at("file").get<std::string>())) << config;
    int pngs = 0;
    for (const auto& f : fs::directory_iterator(out)) {
      if (f.path().extension() == ".png") {
        EXPECT_TRUE(is_png(f.path())) << f.path();
        ++pngs;
      }
    }
    EXPECT_GE(pngs, 2) << config;
    EXPECT_TRUE(fs::exists(out / "summary.txt"));
  }
  EXPECT_GE(folders, 8);
}

TEST(ListCommand, NamesEverySchemeOptimiserAndReproduction) {
  ScratchDir scratch("list");
  const CommandResult r = run_afc("list", scratch);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"gp_robust_fnn", "observer_it2_fnn", "hybrid_petri_fnn", "hinf_tracking",
                           "mimo_regularised_fuzzy", "LN_BOBYQA", "GN_ISRES", "GN_CRS2_LM",
                           "seed004_two_link_robot", "seed001_type1_vs_type2"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST(ReproduceCommand, BadConfigsNameTheFieldAndWriteNothing) {
  ScratchDir scratch("reproduce-bad");
  const fs::path out = scratch.path() / "out";
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"format: afc-reproduce\nversion: 1\nreproduction: seed009\n",
       "reproduction: unknown reproduction 'seed009'"},
      {"format: afc-tune\nversion: 1\nreproduction: seed004_two_link_robot\n", "format:"},
      {"format: afc-reproduce\nversion: 2\nreproduction: seed004_two_link_robot\n", "version:"},
      {"format: afc-reproduce\nversion: 1\nreproduction: seed004_two_link_robot\noptions: {bounds: "
       "[150, -1]}\n",
       "options.bounds[1]: an input bound must be > 0"},
      {"format: afc-reproduce\nversion: 1\nreproduction: seed002_pendulum_alpha_sweep\noptions: "
       "{alfas: [0.3]}\n",
       "options.alfas: unknown key"},
  };
  for (const Case& c : cases) {
    const fs::path config = scratch.path() / "bad.yaml";
    write_text(config, c.text);
    const CommandResult r =
        run_afc("reproduce '" + config.string() + "' --out '" + out.string() + "'", scratch);
    EXPECT_EQ(r.exit_code, 2) << c.text;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.text;
  }
}

}  // namespace
}  // namespace afc::test

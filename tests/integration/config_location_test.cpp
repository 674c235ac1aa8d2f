// Errors about a YAML config carry the line and column where the field at fault is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "config.hpp"
#include "example_tune_command.hpp"
#include "yaml_json.hpp"

namespace afc::cli {
namespace {

// Lines (1-based) and columns of this text are counted by hand in the comments.
const char* const kText =
    "top: 1\n"                     // 1: top at column 1
    "section:\n"                   // 2: section at column 1
    "  scalar: 2.5\n"              // 3: section.scalar at column 3
    "  list: [10, 20, 30]\n"       // 4: list[1] at column 14
    "  items:\n"                   // 5
    "    - {name: a, value: 1}\n"  // 6: items[0] at column 7, items[0].value at column 17
    "    - name: b\n"              // 7: items[1] and items[1].name at column 7
    "      value: 2\n";            // 8: items[1].value at column 7

TEST(YamlLocations, PlacesMembersAtTheirKeysAndElementsAtThemselves) {
  const YamlDocument d = parse_yaml_document(kText, "t.yaml");
  const auto at = [&](const std::string& field) {
    const auto where = d.locations.find(field);
    EXPECT_TRUE(where.has_value()) << field;
    return where ? std::make_pair(where->line, where->column) : std::make_pair(0, 0);
  };
  EXPECT_EQ(at("top"), std::make_pair(1, 1));
  EXPECT_EQ(at("section"), std::make_pair(2, 1));
  EXPECT_EQ(at("section.scalar"), std::make_pair(3, 3));
  EXPECT_EQ(at("section.list[1]"), std::make_pair(4, 14));
  EXPECT_EQ(at("section.items[0]"), std::make_pair(6, 7));
  EXPECT_EQ(at("section.items[0].value"), std::make_pair(6, 17));
  EXPECT_EQ(at("section.items[1].name"), std::make_pair(7, 7));
  EXPECT_EQ(at("section.items[1].value"), std::make_pair(8, 7));
  // A missing key is placed at the mapping it is missing from.
  EXPECT_EQ(at("section.items[1].missing"), std::make_pair(7, 7));
  EXPECT_EQ(at("section.absent"), std::make_pair(2, 1));
  EXPECT_EQ(at("nowhere"), std::make_pair(1, 1));  // the document: its first key
}

TEST(YamlLocations, LocateAddsThePlaceToErrorsAboutThisFileOnly) {
  const YamlDocument d = parse_yaml_document(kText, "t.yaml");
  const io::InputError located =
      d.locations.locate(io::InputError("t.yaml", "section.scalar", "bad"));
  EXPECT_EQ(located.line(), 3);
  EXPECT_EQ(located.column(), 3);
  EXPECT_STREQ(located.what(), "t.yaml:3:3: section.scalar: bad");
  EXPECT_EQ(located.field(), "section.scalar");
  EXPECT_EQ(located.reason(), "bad");
  const io::InputError other = d.locations.locate(io::InputError("out", "--out", "bad"));
  EXPECT_EQ(other.line(), 0);
  EXPECT_STREQ(other.what(), "out: --out: bad");
}

// An error on a known line of an afc-tune config: the last radius of the bad-input base, made 0.
TEST(ConfigErrors, TuneConfigErrorNamesLineAndColumn) {
  std::string text;
  {
    std::ifstream in(std::string(AFC_SOURCE_DIR) + "/tests/bad_input/base/tune.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string find = "    radii: [30.0, 30.0, 30.0, 15.0]\n";
  ASSERT_NE(text.find(find), std::string::npos);
  text.replace(text.find(find), find.size(), "    radii: [30.0, 30.0, 30.0, 0.0]\n");
  const std::size_t at = text.find("0.0]\n", text.find("radii:"));
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const int column = static_cast<int>(at - text.rfind('\n', at));
  try {
    parse_tune_config(text, "base.yaml");
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.field(), "controller.adaptation.radii[3]");
    EXPECT_EQ(e.line(), line);
    EXPECT_EQ(e.column(), column);
    EXPECT_EQ(std::string(e.what()).rfind("base.yaml:" + std::to_string(line) + ":" +
                                              std::to_string(column) + ": controller.adaptation",
                                          0),
              0u)
        << e.what();
  }
}

// The same for a seed example's tune file: the key "algorithm" on line 5, column 16.
TEST(ConfigErrors, ExampleTuneConfigErrorNamesLineAndColumn) {
  const std::string text =
      "format: afc-tune-example\n"
      "version: 1\n"
      "example: seed002_pendulum\n"
      "tuning:\n"
      "  optimiser: [{algorithm: LD_LBFGS, max_evaluations: 3}]\n"
      "  cost: {ise_weight: 1}\n";
  try {
    parse_example_tune_config(text, "x.yaml");
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.field(), "tuning.optimiser[0].algorithm");
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.column(), 16);
  }
}

}  // namespace
}  // namespace afc::cli

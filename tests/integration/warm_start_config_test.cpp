// tuning.warm_start in a tune file: "identification" and "none" are read, anything else is refused
// with the field named.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "afc/io/input_error.hpp"
#include "config.hpp"

namespace afc::cli {
namespace {

std::string seed000_tune_file() {
  std::ifstream in(std::string(AFC_SOURCE_DIR) + "/examples/seed000_pendulum/tune.yaml");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The tune file with `line` added to its tuning section.
std::string with_tuning_line(const std::string& line) {
  std::string text = seed000_tune_file();
  const std::size_t at = text.find("\ntuning:\n");
  EXPECT_NE(at, std::string::npos);
  text.insert(at + 9, "  " + line + "\n");
  return text;
}

TEST(WarmStartConfig, IsReadFromTheTuningSection) {
  EXPECT_EQ(parse_tune_config(seed000_tune_file(), "tune.yaml").problem.warm_start,
            tuning::WarmStart::kNone);
  EXPECT_EQ(parse_tune_config(with_tuning_line("warm_start: identification"), "t.yaml")
                .problem.warm_start,
            tuning::WarmStart::kIdentification);
  EXPECT_EQ(parse_tune_config(with_tuning_line("warm_start: none"), "t.yaml").problem.warm_start,
            tuning::WarmStart::kNone);
  try {
    parse_tune_config(with_tuning_line("warm_start: guess"), "t.yaml");
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tuning.warm_start"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afc::cli

// The bad-input catalogue (tests/bad_input/catalogue.json, written by make_cases.py): every case
// runs the afc binary on a scratch copy of one file in tests/bad_input/cases/ and must fail with
// the catalogue's exit code and an "error: FILE: FIELD: reason" line containing its message
// ("error: FILE:LINE:COLUMN: FIELD: reason" for a case that states where in its YAML the field
// at fault is written), leaving nothing behind in the scratch directory (no output file, no
// temporary).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "afc/io/frozen_file.hpp"
#include "afc/io/sha256.hpp"

namespace afc::test {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(AFC_SOURCE_DIR) / "tests" / "bad_input";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Case {
  std::string name, category, file, args, message, description, known_bug;
  int exit_code = 2;
  int line = 0, column = 0;  ///< 1-based; 0 when the message names no place
  bool sealed = false;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

nlohmann::json load_catalogue() {
  return nlohmann::json::parse(read_text(kRoot / "catalogue.json"));
}

// The cases, or none when the catalogue cannot be read (CatalogueTest then says why).
std::vector<Case> load_cases() {
  std::vector<Case> out;
  try {
    const nlohmann::json catalogue = load_catalogue();
    for (const auto& j : catalogue.at("cases")) {
      Case c;
      c.name = j.at("name").get<std::string>();
      c.category = j.at("category").get<std::string>();
      c.file = j.at("file").get<std::string>();
      c.args = j.at("args").get<std::string>();
      c.exit_code = j.at("exit_code").get<int>();
      c.message = j.at("message").get<std::string>();
      c.description = j.at("description").get<std::string>();
      c.sealed = j.value("sealed", false);
      c.line = j.value("line", 0);
      c.column = j.value("column", 0);
      c.known_bug = j.value("known_bug", std::string());
      out.push_back(std::move(c));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bad_input_tests: cannot read the catalogue: %s\n", e.what());
    out.clear();
  }
  return out;
}

/// A fresh directory under the system temp dir, removed at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("afc-bad-input-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct AfcRun {
  std::string command;
  int exit_code = -1;  // -1: killed by a signal (a crash)
  std::string out, err;
};

// Runs afc with `args` (whitespace-separated words; {input} and {out} replaced by the paths, each
// word shell-quoted). stdout and stderr are captured in `captures`, outside the case's directory.
AfcRun run_afc(const std::string& args, const fs::path& input, const fs::path& out,
               const fs::path& captures) {
  std::istringstream words(args);
  std::string command = shell_quote(AFC_BINARY), word;
  while (words >> word) {
    for (const auto& [key, value] : {std::pair<std::string, std::string>{"{input}", input.string()},
                                     std::pair<std::string, std::string>{"{out}", out.string()}}) {
      for (std::size_t at = word.find(key); at != std::string::npos; at = word.find(key))
        word.replace(at, key.size(), value);
    }
    command += " " + shell_quote(word);
  }
  const fs::path out_file = captures / "stdout.txt", err_file = captures / "stderr.txt";
  AfcRun r;
  r.command = command;
  const int status = std::system((command + " > " + shell_quote(out_file.string()) + " 2> " +
                                  shell_quote(err_file.string()) + " < /dev/null")
                                     .c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out_file);
  r.err = read_text(err_file);
  return r;
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  return names;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, FailsWithItsMessageAndLeavesNothingBehind) {
  const Case& c = GetParam();
  if (!c.known_bug.empty())
    GTEST_SKIP() << "known afc bug, expected to fail until fixed: " << c.known_bug;
  ScratchDir scratch(c.name);
  const fs::path dir = scratch.path() / "case";
  fs::create_directories(dir);
  const fs::path input = dir / c.file, out = dir / "out";
  fs::copy_file(kRoot / "cases" / c.file, input);

  const AfcRun r = run_afc(c.args, input, out, scratch.path());
  const std::string context = c.description + "\n  command: " + r.command + "\n  stderr: " + r.err;
  EXPECT_EQ(r.exit_code, c.exit_code) << context;
  const std::string place =
      c.line > 0 ? ":" + std::to_string(c.line) + ":" + std::to_string(c.column) : std::string();
  const std::string prefix = "error: " + input.string() + place + ": ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "expected the message to start with " << prefix << "\n"
                                        << context;
  EXPECT_NE(r.err.find(c.message), std::string::npos)
      << "expected the message to contain: " << c.message << "\n"
      << context;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected one line\n" << context;
  EXPECT_FALSE(fs::exists(out)) << "output written for bad input\n" << context;
  EXPECT_EQ(entries(dir), std::set<std::string>{c.file}) << "files left behind\n" << context;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(load_cases()),
                         [](const auto& test_case) { return test_case.param.name; });

TEST(CatalogueTest, IsCompleteAndDocumented) {
  nlohmann::json catalogue;
  ASSERT_NO_THROW(catalogue = load_catalogue()) << kRoot / "catalogue.json";
  const std::vector<Case> cases = load_cases();
  ASSERT_EQ(cases.size(), catalogue.at("cases").size()) << "a case lacks a field";
  EXPECT_GE(cases.size(), 35u);
  std::set<std::string> names, files, categories;
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    EXPECT_TRUE(files.insert(c.file).second) << "two cases share " << c.file;
    EXPECT_TRUE(fs::is_regular_file(kRoot / "cases" / c.file)) << c.file;
    EXPECT_NE(c.args.find("{input}"), std::string::npos) << c.name;
    EXPECT_FALSE(c.message.empty()) << c.name;
    EXPECT_FALSE(c.description.empty()) << c.name;
    EXPECT_EQ(c.exit_code, 2) << c.name << ": every catalogued case is bad input";
    // Errors about a YAML config name the line and column of the field at fault.
    const bool yaml = fs::path(c.file).extension() == ".yaml";
    if (yaml && !read_text(kRoot / "cases" / c.file).empty()) {
      EXPECT_GT(c.line, 0) << c.name << ": a YAML case states the line of its fault";
      EXPECT_GT(c.column, 0) << c.name;
    }
    categories.insert(c.category);
  }
  for (const auto& e : fs::directory_iterator(kRoot / "cases"))
    EXPECT_TRUE(files.count(e.path().filename().string())) << "not catalogued: " << e.path();
  for (const char* wanted :
       {"truncated", "wrong type", "wrong dimensions", "NaN/Inf", "negative widths",
        "zeta outside [1, 2]", "non-Hurwitz gains", "P/Q not positive definite", "checksum",
        "format and version", "unknown scheme", "huge sizes"}) {
    EXPECT_TRUE(categories.count(wanted)) << "no case of category " << wanted;
  }
}

// A sealed frozen case carries the checksum of its edited contents, computed by make_cases.py: it
// must be the one afc computes, or the case would test the checksum instead of its field.
TEST(CatalogueTest, SealedCasesHaveValidChecksums) {
  int sealed = 0;
  for (const Case& c : load_cases()) {
    if (!c.sealed)
      continue;
    ++sealed;
    nlohmann::json j = nlohmann::json::parse(read_text(kRoot / "cases" / c.file));
    const std::string stated = j.at("checksum").get<std::string>();
    j.erase("checksum");
    EXPECT_EQ(stated, "sha256:" + io::sha256_hex(io::canonical_text(j))) << c.name;
  }
  EXPECT_GT(sealed, 0);
}

// The bases the cases were made from are accepted, so each case fails because of its one change.
TEST(CatalogueTest, BaseInputsAreAccepted) {
  ScratchDir scratch("bases");
  const fs::path base = kRoot / "base";
  const struct {
    const char* args;
    const char* input;
  } kRuns[] = {
      {"tune {input} --out {out}", "tune.yaml"},
      {"design {input} --out {out}", "mimo_regularised_fuzzy_tune.yaml"},
      {"design {input} --out {out}", "observer_it2_fnn_tune.yaml"},
      {"verify {input}", "gp_robust_fnn.afc.json"},
      {"verify {input}", "hybrid_petri_fnn.afc.json"},
      {"verify {input}", "observer_it2_fnn.afc.json"},
      {"simulate {input} --trace {out}", "gp_robust_fnn.afc.json"},
      {"export {input} --out {out}", "gp_robust_fnn.afc.json"},
      {"solve care {input}", "care.json"},
      {"reproduce {input} --out {out}", "reproduce.yaml"},
  };
  for (const auto& run : kRuns) {
    const fs::path out = scratch.path() / "out";
    fs::remove_all(out);
    const AfcRun r = run_afc(run.args, base / run.input, out, scratch.path());
    EXPECT_EQ(r.exit_code, 0) << r.command << "\n" << r.err;
    if (std::string(run.args).find("{out}") != std::string::npos) {
      EXPECT_TRUE(fs::exists(out)) << r.command;
    }
  }
}

}  // namespace
}  // namespace afc::test

// Helpers of the integration tests: scratch directories and running the afc binary.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace afc::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

/// A fresh, empty directory under the system temp dir, removed at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("afc-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the afc binary with `args` (already shell-quoted), capturing stdout and stderr.
inline CommandResult run_afc(const std::string& args, const ScratchDir& scratch) {
  const auto out = scratch.path() / "stdout.txt", err = scratch.path() / "stderr.txt";
  const std::string command = std::string("'") + AFC_BINARY + "' " + args + " > '" + out.string() +
                              "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// `text` with every "max_evaluations: N" set to `evaluations` (a small budget for a test run).
inline std::string with_max_evaluations(const std::string& text, int evaluations) {
  return std::regex_replace(text, std::regex("max_evaluations: [0-9]+"),
                            "max_evaluations: " + std::to_string(evaluations));
}

/// An `afc tune` run in a scratch directory: the config it read, the directory it wrote and what
/// it printed.
struct ScratchTune {
  std::filesystem::path config;  ///< SCRATCH/tune.yaml
  std::filesystem::path out;     ///< SCRATCH/out
  CommandResult result;
};

/// Writes `config_text` to SCRATCH/tune.yaml and runs `afc tune` on it with --out SCRATCH/out and
/// `extra_args` (already shell-quoted, e.g. "--report").
inline ScratchTune tune_in_scratch(const ScratchDir& scratch, const std::string& config_text,
                                   const std::string& extra_args = "") {
  ScratchTune run;
  run.config = scratch.path() / "tune.yaml";
  run.out = scratch.path() / "out";
  write_text(run.config, config_text);
  run.result = run_afc("tune '" + run.config.string() + "' --out '" + run.out.string() + "'" +
                           (extra_args.empty() ? "" : " " + extra_args),
                       scratch);
  return run;
}

inline std::string source_path(const std::string& relative) {
  return std::string(AFC_SOURCE_DIR) + "/" + relative;
}

}  // namespace afc::test

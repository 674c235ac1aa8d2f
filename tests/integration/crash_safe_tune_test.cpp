// `afc tune` killed, interrupted and resumed, through the real binary: a kill -9 loses nothing a
// resume cannot recover, SIGINT and SIGTERM end the run with the best so far in a sound frozen
// file, and no reader ever sees a half-written output (docs/reliability.md, "Crash-safe tuning").
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace afc::test {
namespace {

namespace fs = std::filesystem;

// tests/data/quick_tune.yaml with a budget of 60 evaluations: long enough (about 30 ms each) to
// be stopped in the middle, short enough to run several times.
std::string sixty_evaluation_config(const std::string& extra_tuning_line = "") {
  std::string text = read_text(source_path("tests/data/quick_tune.yaml"));
  const std::string budget = "max_evaluations: 8";
  const auto at = text.find(budget);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, budget.size(),
               "max_evaluations: 60" +
                   (extra_tuning_line.empty() ? std::string() : "\n  " + extra_tuning_line));
  return text;
}

// The afc binary run in the background, so that it can be signalled.
class BackgroundAfc {
 public:
  BackgroundAfc(const std::vector<std::string>& args, const fs::path& log_dir) {
    std::vector<std::string> all = {AFC_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = (log_dir / "bg-stdout.txt").string();
    err_path_ = (log_dir / "bg-stderr.txt").string();
    pid_ = ::fork();
    if (pid_ == 0) {  // the child: only async-signal-safe calls until exec
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~BackgroundAfc() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  void signal(int number) const { ::kill(pid_, number); }
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    return status;
  }
  std::string stderr_text() const { return read_text(err_path_); }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string err_path_;
};

std::size_t complete_lines(const fs::path& p) {
  const std::string text = read_text(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Waits until the checkpoint log holds `evaluations` complete evaluation lines.
bool wait_for_evaluations(const fs::path& log, std::size_t evaluations) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(log) && complete_lines(log) >= 1 + evaluations)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// The frozen file without what differs between any two runs (date, duration, the resume count,
// and the checksum over them).
nlohmann::json tuned_result(const fs::path& params) {
  nlohmann::json j = nlohmann::json::parse(read_text(params));
  j.erase("checksum");
  for (const char* key : {"created", "seconds", "replayed_evaluations"})
    j["provenance"].erase(key);
  return j;
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

const std::set<std::string> kOutputs = {"checkpoint.jsonl", "convergence.csv", "params.afc.json",
                                        "summary.txt", "trace.csv"};

class CrashSafeTune : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir("crash-safe-tune");
    config_ = (scratch_->path() / "tune.yaml").string();
    write_text(config_, sixty_evaluation_config());
    reference_ = scratch_->path() / "reference";
    const CommandResult r =
        run_afc("tune '" + config_ + "' --out '" + reference_.string() + "'", *scratch_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Not a terminal: no progress line, so standard error is empty.
    EXPECT_EQ(r.err, "");
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }

  static void expect_reference_result(const fs::path& dir) {
    EXPECT_EQ(tuned_result(dir / "params.afc.json"), tuned_result(reference_ / "params.afc.json"));
    EXPECT_EQ(read_text(dir / "convergence.csv"), read_text(reference_ / "convergence.csv"));
    EXPECT_EQ(read_text(dir / "trace.csv"), read_text(reference_ / "trace.csv"));
  }

  static ScratchDir* scratch_;
  static std::string config_;
  static fs::path reference_;
};
ScratchDir* CrashSafeTune::scratch_ = nullptr;
std::string CrashSafeTune::config_;
fs::path CrashSafeTune::reference_;

TEST_F(CrashSafeTune, UninterruptedRunLogsEveryEvaluation) {
  EXPECT_EQ(files_in(reference_), kOutputs);
  // The header and one line per evaluation (the budget: 60).
  EXPECT_EQ(complete_lines(reference_ / "checkpoint.jsonl"), 61u);
  EXPECT_NE(read_text(reference_ / "summary.txt").find("60 evaluations, evaluation budget used"),
            std::string::npos);
}

TEST_F(CrashSafeTune, KillNineThenResumeGivesTheUninterruptedResult) {
  const fs::path out = scratch_->path() / "killed";
  {
    BackgroundAfc afc({"tune", config_, "--out", out.string()}, scratch_->path());
    ASSERT_TRUE(wait_for_evaluations(out / "checkpoint.jsonl", 10));
    afc.signal(SIGKILL);
    const int status = afc.wait();
    ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  }
  const std::size_t logged = complete_lines(out / "checkpoint.jsonl") - 1;
  ASSERT_LT(logged, 60u);
  const CommandResult r =
      run_afc("tune '" + config_ + "' --out '" + out.string() + "' --resume", *scratch_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("resumed: " + std::to_string(logged) + " evaluations replayed"),
            std::string::npos)
      << r.out;
  expect_reference_result(out);
  EXPECT_EQ(complete_lines(out / "checkpoint.jsonl"), 61u);
  EXPECT_EQ(files_in(out), kOutputs);
}

class CrashSafeTuneSignal : public CrashSafeTune, public ::testing::WithParamInterface<int> {};

TEST_P(CrashSafeTuneSignal, StopsWithTheBestSoFarInASoundFileAndResumes) {
  const int number = GetParam();
  const std::string name = number == SIGINT ? "SIGINT" : "SIGTERM";
  const fs::path out = scratch_->path() / ("signal-" + name);
  BackgroundAfc afc({"tune", config_, "--out", out.string()}, scratch_->path());
  ASSERT_TRUE(wait_for_evaluations(out / "checkpoint.jsonl", 10));
  afc.signal(number);
  const int status = afc.wait();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 128 + number);
  EXPECT_NE(afc.stderr_text().find("stopped by " + name), std::string::npos) << afc.stderr_text();

  // Every output is there, complete, and nothing else (no temporary left behind).
  EXPECT_EQ(files_in(out), kOutputs);
  const CommandResult verify =
      run_afc("verify '" + (out / "params.afc.json").string() + "'", *scratch_);
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
  const nlohmann::json frozen = nlohmann::json::parse(read_text(out / "params.afc.json"));
  EXPECT_EQ(frozen["provenance"]["stop_reason"], "interrupted");
  const int evaluations = frozen["provenance"]["evaluations"];
  EXPECT_GE(evaluations, 10);
  EXPECT_LT(evaluations, 60);
  EXPECT_EQ(complete_lines(out / "checkpoint.jsonl"), 1u + static_cast<std::size_t>(evaluations));
  // The frozen controller is the best of the evaluations made: its cost is the least logged
  // (or the starting configuration's, which competes too).
  std::istringstream convergence(read_text(out / "convergence.csv"));
  std::string line;
  std::getline(convergence, line);  // the column names
  int rows = 0;
  double least = frozen["provenance"]["starting_cost"].get<double>();
  while (std::getline(convergence, line)) {
    ++rows;
    const auto first = line.find(','), second = line.find(',', first + 1);
    least = std::min(least, std::stod(line.substr(first + 1, second - first - 1)));
  }
  EXPECT_EQ(rows, evaluations);
  EXPECT_EQ(frozen["provenance"]["aggregate_cost"].get<double>(), least);

  const CommandResult resumed =
      run_afc("tune '" + config_ + "' --out '" + out.string() + "' --resume", *scratch_);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_reference_result(out);
}

INSTANTIATE_TEST_SUITE_P(CrashSafe, CrashSafeTuneSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(param.param == SIGINT ? "Sigint" : "Sigterm");
                         });

TEST_F(CrashSafeTune, ResumeIsRefusedForAnEditedConfigOrAMissingLog) {
  const fs::path out = scratch_->path() / "edited";
  fs::create_directories(out);
  fs::copy(reference_, out, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::string edited = (scratch_->path() / "edited.yaml").string();
  write_text(edited, read_text(config_) + "# one more comment\n");
  const std::string before = read_text(out / "params.afc.json");
  const CommandResult r =
      run_afc("tune '" + edited + "' --out '" + out.string() + "' --resume", *scratch_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: " + (out / "checkpoint.jsonl").string() +
                            ": checkpoint: written for a different config",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(read_text(out / "params.afc.json"), before);  // the outputs are left alone
  EXPECT_EQ(files_in(out), kOutputs);

  const fs::path empty = scratch_->path() / "nothing-to-resume";
  const CommandResult missing =
      run_afc("tune '" + config_ + "' --out '" + empty.string() + "' --resume", *scratch_);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find(": checkpoint: "), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("no log to resume"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(empty / "params.afc.json"));
}

TEST_F(CrashSafeTune, WallTimeBudgetEndsTheRunAndSaysSo) {
  const std::string config = (scratch_->path() / "timed.yaml").string();
  std::string text = sixty_evaluation_config("max_seconds: 0.2");
  text.replace(text.find("max_evaluations: 60"), 19, "max_evaluations: 100000");
  write_text(config, text);
  const fs::path out = scratch_->path() / "timed";
  const CommandResult r = run_afc("tune '" + config + "' --out '" + out.string() + "'", *scratch_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(out / "summary.txt").find("time budget used"), std::string::npos);
  const nlohmann::json frozen = nlohmann::json::parse(read_text(out / "params.afc.json"));
  EXPECT_EQ(frozen["provenance"]["stop_reason"], "time budget used");
  EXPECT_LT(frozen["provenance"]["evaluations"].get<int>(), 100000);

  write_text(config, sixty_evaluation_config("max_seconds: -1"));
  const CommandResult bad = run_afc(
      "tune '" + config + "' --out '" + (scratch_->path() / "bad").string() + "'", *scratch_);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("tuning.max_seconds: must be > 0"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(scratch_->path() / "bad"));
}

}  // namespace
}  // namespace afc::test

// The checkpoint log of minimize_bounded: a resumed search is the uninterrupted one, bit for bit;
// logs of other searches are refused; budgets and the stop flag end a search with its best so far.
#include "afc/tuning/checkpoint.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "afc/io/input_error.hpp"
#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/progress_line.hpp"
#include "checkpoint_test_files.hpp"

namespace afc::tuning {
namespace {

namespace fs = std::filesystem;

using test::first_lines;
using test::read_text;
using test::same_bits;
using test::ScratchDir;
using test::write_text;

// Three parameters, two on log scales, and a smooth cost with its minimum inside the box at
// (2, 0.3, 40): a search that takes dozens of evaluations, cheap enough to run many times.
std::vector<TunableParameter> parameters() {
  return {{"gain", 0.1, 10.0, Scale::kLog},
          {"offset", -1.0, 1.0, Scale::kLinear},
          {"rate", 1.0, 1000.0, Scale::kLog}};
}
const std::vector<double> kStart = {1.0, 0.0, 10.0};

double bowl(const std::vector<double>& x) {
  const double a = std::log(x[0] / 2.0), b = x[1] - 0.3, c = std::log(x[2] / 40.0);
  return a * a + 3.0 * b * b + c * c + 0.5 * a * c + 0.1 * std::sin(5.0 * b);
}

SearchOptions options_for(const std::string& algorithm, const std::string& log_path) {
  SearchOptions o;
  o.algorithm = algorithm;
  o.max_evaluations = 70;
  o.relative_tolerance = 1e-10;  // so that the budget, not the tolerance, ends the search
  o.seed = 7;
  o.checkpoint.path = log_path;
  o.checkpoint.source_sha256 = "0123abcd";
  return o;
}

void expect_identical(const SearchResult& a, const SearchResult& b) {
  ASSERT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.best_values.size(), b.best_values.size());
  for (std::size_t i = 0; i < a.best_values.size(); ++i)
    EXPECT_TRUE(same_bits(a.best_values[i], b.best_values[i])) << "parameter " << i;
  EXPECT_TRUE(same_bits(a.best_cost, b.best_cost));
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_TRUE(same_bits(a.history[k].cost, b.history[k].cost)) << "evaluation " << k + 1;
    EXPECT_EQ(a.history[k].values, b.history[k].values) << "evaluation " << k + 1;
  }
}

class ResumeTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumeTest, ResumingATruncatedLogGivesTheUninterruptedResultBitForBit) {
  ScratchDir dir(std::string("resume-") + GetParam());
  const SearchResult full =
      minimize_bounded(parameters(), kStart, bowl, options_for(GetParam(), dir.file("full.jsonl")));
  ASSERT_GT(full.evaluations, 30);
  const std::string full_log = read_text(dir.file("full.jsonl"));

  const int kept = 17;
  write_text(dir.file("cut.jsonl"), first_lines(full_log, kept));
  SearchOptions resume = options_for(GetParam(), dir.file("cut.jsonl"));
  resume.checkpoint.resume = true;
  int live_calls = 0;
  const SearchResult resumed = minimize_bounded(
      parameters(), kStart,
      [&](const std::vector<double>& x) {
        ++live_calls;
        return bowl(x);
      },
      resume);
  expect_identical(full, resumed);
  EXPECT_EQ(resumed.replayed_evaluations, kept);
  EXPECT_EQ(live_calls, full.evaluations - kept);  // the logged candidates were not re-evaluated

  // The continued log holds the same evaluations as the uninterrupted one.
  const CheckpointLog a = read_checkpoint(dir.file("full.jsonl"));
  const CheckpointLog b = read_checkpoint(dir.file("cut.jsonl"));
  ASSERT_EQ(a.entries.size(), b.entries.size());
  for (std::size_t k = 0; k < a.entries.size(); ++k) {
    EXPECT_EQ(a.entries[k].values, b.entries[k].values);
    EXPECT_TRUE(same_bits(a.entries[k].cost, b.entries[k].cost));
  }
}

// A local method, a simplex method and a stochastic global one (which replays its seeded draws).
INSTANTIATE_TEST_SUITE_P(Algorithms, ResumeTest,
                         ::testing::Values("LN_BOBYQA", "LN_SBPLX", "GN_CRS2_LM"));

TEST(Checkpoint, LogHoldsEveryEvaluationExactly) {
  ScratchDir dir("exact");
  const SearchResult r =
      minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", dir.file("log")));
  const CheckpointLog log = read_checkpoint(dir.file("log"));
  EXPECT_FALSE(log.partial_last_line);
  EXPECT_EQ(log.header.source_sha256, "0123abcd");
  EXPECT_EQ(log.header.algorithm, "LN_BOBYQA");
  EXPECT_EQ(log.header.seed, 7u);
  EXPECT_EQ(log.header.initial, kStart);
  ASSERT_EQ(log.entries.size(), static_cast<std::size_t>(r.evaluations));
  for (std::size_t k = 0; k < log.entries.size(); ++k) {
    EXPECT_EQ(log.entries[k].evaluation, static_cast<int>(k) + 1);
    EXPECT_EQ(log.entries[k].values, r.history[k].values);
    // The logged cost is the cost of the logged values, to the last bit.
    EXPECT_TRUE(same_bits(log.entries[k].cost, bowl(log.entries[k].values)));
    if (k > 0) {
      EXPECT_GE(log.entries[k].elapsed_seconds, log.entries[k - 1].elapsed_seconds);
    }
  }
}

TEST(Checkpoint, NumbersReadBackToTheSameDouble) {
  ScratchDir dir("numbers");
  CheckpointHeader h;
  h.algorithm = "LN_BOBYQA";
  h.max_evaluations = 3;
  h.parameters = {{"p", -1.0, 1.0, Scale::kLinear}};
  h.initial = {0.0};
  const std::vector<double> samples = {-0.0,
                                       0.1,
                                       1.0 / 3.0,
                                       -2.5e-310,  // subnormal
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::min(),
                                       std::nextafter(1.0, 2.0),
                                       12345678901234567.0};
  std::string text = checkpoint_header_line(h);
  for (std::size_t k = 0; k < samples.size(); ++k)
    text += checkpoint_entry_line({static_cast<int>(k) + 1, {samples[k]}, samples[k], 0.5});
  write_text(dir.file("log"), text);
  const CheckpointLog log = read_checkpoint(dir.file("log"));
  ASSERT_EQ(log.entries.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_TRUE(same_bits(log.entries[k].values[0], samples[k])) << exact_number(samples[k]);
    EXPECT_TRUE(same_bits(log.entries[k].cost, samples[k])) << exact_number(samples[k]);
  }
}

TEST(Checkpoint, PartialLastLineIsIgnoredAndCutBeforeAppending) {
  ScratchDir dir("partial");
  const SearchResult full =
      minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", dir.file("full")));
  const std::string full_log = read_text(dir.file("full"));
  const std::string ten = first_lines(full_log, 10);
  const std::string eleventh = first_lines(full_log, 11).substr(ten.size());
  // A kill in the middle of the write of evaluation 11.
  write_text(dir.file("cut"), ten + eleventh.substr(0, eleventh.size() / 2));
  const CheckpointLog cut = read_checkpoint(dir.file("cut"));
  EXPECT_TRUE(cut.partial_last_line);
  EXPECT_EQ(cut.entries.size(), 10u);
  EXPECT_EQ(cut.complete_bytes, ten.size());

  SearchOptions resume = options_for("LN_BOBYQA", dir.file("cut"));
  resume.checkpoint.resume = true;
  const SearchResult resumed = minimize_bounded(parameters(), kStart, bowl, resume);
  expect_identical(full, resumed);
  EXPECT_EQ(resumed.replayed_evaluations, 10);
  const CheckpointLog after = read_checkpoint(dir.file("cut"));
  EXPECT_FALSE(after.partial_last_line);
  EXPECT_EQ(after.entries.size(), static_cast<std::size_t>(full.evaluations));
}

// The reason of the io::InputError that `run` throws, which must name the log and "checkpoint".
template <typename Run>
std::string checkpoint_refusal(const std::string& path, Run run) {
  try {
    run();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "checkpoint");
    return e.reason();
  }
  ADD_FAILURE() << "not refused";
  return {};
}

TEST(Checkpoint, LogOfAnotherSearchIsRefused) {
  ScratchDir dir("mismatch");
  const std::string path = dir.file("log");
  minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", path));
  const std::string original = read_text(path);
  auto resume_with = [&](auto change) {
    write_text(path, original);
    SearchOptions o = options_for("LN_BOBYQA", path);
    o.checkpoint.resume = true;
    std::vector<TunableParameter> p = parameters();
    std::vector<double> start = kStart;
    change(o, p, start);
    return checkpoint_refusal(path, [&] { minimize_bounded(p, start, bowl, o); });
  };
  using P = std::vector<TunableParameter>;
  using V = std::vector<double>;
  EXPECT_NE(resume_with([](SearchOptions& o, P&, V&) {
              o.checkpoint.source_sha256 = "ffff";
            }).find("different config"),
            std::string::npos);
  EXPECT_NE(resume_with([](SearchOptions& o, P&, V&) { o.seed = 8; }).find("seed 7, not 8"),
            std::string::npos);
  EXPECT_NE(resume_with([](SearchOptions& o, P&, V&) {
              o.algorithm = "LN_SBPLX";
            }).find("optimiser LN_BOBYQA, not LN_SBPLX"),
            std::string::npos);
  EXPECT_NE(resume_with([](SearchOptions&, P& p, V&) {
              p[2].upper = 2000.0;
            }).find("parameter rate: bounds"),
            std::string::npos);
  EXPECT_NE(resume_with([](SearchOptions&, P& p, V&) { p[1].name = "bias"; }).find("'offset'"),
            std::string::npos);
  EXPECT_NE(
      resume_with([](SearchOptions&, P&, V& start) { start[0] = 1.5; }).find("starting point"),
      std::string::npos);
  // The refused log is left as it was.
  EXPECT_EQ(read_text(path), original);
}

TEST(Checkpoint, LoggedValuesTheOptimiserDoesNotAskForAreRefused) {
  ScratchDir dir("diverge");
  const std::string path = dir.file("log");
  minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", path));
  // Evaluation 5's first value moved by one unit in the last place.
  CheckpointLog log = read_checkpoint(path);
  std::string text = checkpoint_header_line(log.header);
  for (CheckpointEntry& e : log.entries) {
    if (e.evaluation == 5)
      e.values[0] = std::nextafter(e.values[0], 100.0);
    text += checkpoint_entry_line(e);
  }
  write_text(path, text);
  SearchOptions o = options_for("LN_BOBYQA", path);
  o.checkpoint.resume = true;
  const std::string why =
      checkpoint_refusal(path, [&] { minimize_bounded(parameters(), kStart, bowl, o); });
  EXPECT_NE(why.find("diverges from the log at evaluation 5"), std::string::npos) << why;

  // A log longer than the search: a run that converges (tolerance reached before its budget),
  // with one more evaluation appended, is refused where the replayed search stops.
  SearchOptions converging = options_for("LN_BOBYQA", path);
  converging.relative_tolerance = 1e-3;
  converging.max_evaluations = 500;
  const SearchResult done = minimize_bounded(parameters(), kStart, bowl, converging);
  ASSERT_LT(done.evaluations, 500);
  CheckpointEntry extra{done.evaluations + 1, kStart, 1.0, 0.0};
  std::ofstream(path, std::ios::app) << checkpoint_entry_line(extra);
  converging.checkpoint.resume = true;
  const std::string longer =
      checkpoint_refusal(path, [&] { minimize_bounded(parameters(), kStart, bowl, converging); });
  EXPECT_NE(
      longer.find("diverges from the log at evaluation " + std::to_string(done.evaluations + 1)),
      std::string::npos)
      << longer;
}

TEST(Checkpoint, BrokenLinesAndMissingLogsAreRefused) {
  ScratchDir dir("broken");
  const std::string path = dir.file("log");
  minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", path));
  const std::string original = read_text(path);
  auto reason_for = [&](const std::string& text) {
    write_text(path, text);
    return checkpoint_refusal(path, [&] { read_checkpoint(path); });
  };
  EXPECT_NE(reason_for("").find("empty"), std::string::npos);
  EXPECT_NE(reason_for(original.substr(0, 20)).find("header is incomplete"), std::string::npos);
  EXPECT_NE(reason_for("{\"format\":\"something\"}\n").find("not a checkpoint log"),
            std::string::npos);
  // A complete line in the middle that is not an entry (not the harmless partial last line).
  const std::string three = first_lines(original, 3);
  EXPECT_NE(reason_for(first_lines(original, 2) + "garbage\n" + original.substr(three.size()))
                .find("line 4: not valid JSON"),
            std::string::npos);
  // Evaluation 3 dropped: entries must be consecutive.
  EXPECT_NE(reason_for(first_lines(original, 2) + original.substr(three.size()))
                .find("evaluation 4 follows evaluation 2"),
            std::string::npos);
  fs::remove(path);
  SearchOptions o = options_for("LN_BOBYQA", path);
  o.checkpoint.resume = true;
  EXPECT_NE(checkpoint_refusal(path, [&] { minimize_bounded(parameters(), kStart, bowl, o); })
                .find("no log to resume"),
            std::string::npos);
}

TEST(Checkpoint, WallTimeBudgetStopsAtTheFirstEvaluationPastIt) {
  ScratchDir dir("time");
  SearchOptions o = options_for("LN_BOBYQA", dir.file("log"));
  o.max_evaluations = 1000;
  o.max_seconds = 0.15;
  const SearchResult r = minimize_bounded(
      parameters(), kStart,
      [](const std::vector<double>& x) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return bowl(x);
      },
      o);
  EXPECT_EQ(r.stop_reason, "time budget used");
  const CheckpointLog log = read_checkpoint(dir.file("log"));
  ASSERT_EQ(log.entries.size(), static_cast<std::size_t>(r.evaluations));
  ASSERT_GE(r.evaluations, 1);
  EXPECT_LT(r.evaluations, 1000);
  // The rule, on the times the log recorded: the last evaluation is the first at or past the
  // budget, every one before it was inside.
  EXPECT_GE(log.entries.back().elapsed_seconds, o.max_seconds);
  if (log.entries.size() >= 2) {
    EXPECT_LT(log.entries[log.entries.size() - 2].elapsed_seconds, o.max_seconds);
  }

  // A resumed search replays the budget from the logged times and stops at the same evaluation,
  // without evaluating anything.
  o.checkpoint.resume = true;
  const SearchResult resumed = minimize_bounded(
      parameters(), kStart,
      [](const std::vector<double>&) -> double { throw std::logic_error("evaluated"); }, o);
  expect_identical(r, resumed);
}

TEST(Checkpoint, StopFlagEndsTheSearchWithItsBestAndTheLogResumes) {
  ScratchDir dir("stop");
  const SearchResult full =
      minimize_bounded(parameters(), kStart, bowl, options_for("LN_BOBYQA", dir.file("full")));
  std::atomic<bool> stop{false};
  SearchOptions o = options_for("LN_BOBYQA", dir.file("log"));
  o.stop_requested = &stop;
  int calls = 0;
  const SearchResult stopped = minimize_bounded(
      parameters(), kStart,
      [&](const std::vector<double>& x) {
        if (++calls == 12)
          stop = true;  // as a signal handler would, during evaluation 12
        return bowl(x);
      },
      o);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.stop_reason, "interrupted");
  ASSERT_EQ(stopped.evaluations, 12);  // the evaluation in progress is finished and kept
  double best = std::numeric_limits<double>::infinity();
  for (const SearchRecord& rec : stopped.history)
    best = std::min(best, rec.cost);
  EXPECT_EQ(stopped.best_cost, best);
  EXPECT_EQ(stopped.best_cost, bowl(stopped.best_values));
  EXPECT_EQ(read_checkpoint(dir.file("log")).entries.size(), 12u);

  o.stop_requested = nullptr;
  o.checkpoint.resume = true;
  expect_identical(full, minimize_bounded(parameters(), kStart, bowl, o));
}

TEST(Checkpoint, StopBeforeAnyEvaluationReturnsTheStart) {
  std::atomic<bool> stop{true};
  SearchOptions o;
  o.stop_requested = &stop;
  const SearchResult r = minimize_bounded(parameters(), kStart, bowl, o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.best_values, kStart);
  EXPECT_EQ(r.best_cost, std::numeric_limits<double>::infinity());
}

TEST(Checkpoint, ExceptionOfTheCostIsRethrownAsIs) {
  SearchOptions o;
  int calls = 0;
  try {
    minimize_bounded(
        parameters(), kStart,
        [&](const std::vector<double>& x) {
          if (++calls == 3)
            throw std::out_of_range("simulator: no such case");
          return bowl(x);
        },
        o);
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "simulator: no such case");
  }
  EXPECT_EQ(calls, 3);
}

TEST(Progress, ReportsEveryEvaluationThenTheEnd) {
  SearchOptions o;
  o.max_evaluations = 20;
  o.feasible_below = 0.5;
  std::vector<SearchProgress> reports;
  o.on_progress = [&](const SearchProgress& p) { reports.push_back(p); };
  const SearchResult r = minimize_bounded(parameters(), kStart, bowl, o);
  ASSERT_EQ(reports.size(), static_cast<std::size_t>(r.evaluations) + 1);
  for (std::size_t k = 0; k + 1 < reports.size(); ++k) {
    EXPECT_EQ(reports[k].evaluations, static_cast<int>(k) + 1);
    EXPECT_EQ(reports[k].best_cost, r.history[k].best_cost);
    EXPECT_EQ(reports[k].best_feasible, r.history[k].best_cost < 0.5);
    EXPECT_FALSE(reports[k].finished);
  }
  EXPECT_TRUE(reports.back().finished);
  EXPECT_EQ(reports.back().best_cost, r.best_cost);
}

TEST(Progress, EtaIsTheRemainingEvaluationsAtThePaceOrTheTimeLeft) {
  SearchProgress p;
  p.evaluations = 30;
  p.replayed = 10;
  p.max_evaluations = 60;
  p.live_seconds = 40.0;  // 20 live evaluations at 2 s
  p.elapsed_seconds = 100.0;
  EXPECT_DOUBLE_EQ(estimated_seconds_left(p), 60.0);
  p.max_seconds = 130.0;
  EXPECT_DOUBLE_EQ(estimated_seconds_left(p), 30.0);
  p.replayed = 30;  // no live pace yet: the time budget is all that is known
  EXPECT_DOUBLE_EQ(estimated_seconds_left(p), 30.0);
  p.max_seconds = std::numeric_limits<double>::infinity();
  EXPECT_LT(estimated_seconds_left(p), 0.0);

  p.replayed = 10;
  p.best_cost = 0.25;
  p.best_feasible = true;
  EXPECT_EQ(format_progress(p),
            "afc tune: 30/60 evaluations (10 from the checkpoint), best 0.25 (feasible), ETA 1:00");
}

TEST(Progress, LineIsRedrawnInPlaceAndRateLimited) {
  std::ostringstream out;
  ProgressLine line(out, /*min_interval_seconds=*/3600.0);
  SearchProgress p;
  p.max_evaluations = 100;
  for (int k = 1; k <= 100; ++k) {
    p.evaluations = k;
    line.update(p);
  }
  p.finished = true;
  line.update(p);
  const std::string text = out.str();
  // The first report and the final one; the final line ends with a newline.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 2);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("100/100 evaluations"), std::string::npos);
}

}  // namespace
}  // namespace afc::tuning

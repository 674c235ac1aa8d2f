// The checkpoint log of the gradient-based back ends (minimize_ipopt with exact or finite-
// difference gradients and a constraint, minimize_least_squares): a search resumed from a log cut
// at any point, a partial last line included, ends as the uninterrupted one, bit for bit, without
// calling the functions for the logged calls; logs of other searches, or that the search diverges
// from, are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "afc/io/input_error.hpp"
#include "afc/tuning/checkpoint.hpp"
#include "afc/tuning/ipopt_search.hpp"
#include "afc/tuning/least_squares_search.hpp"
#include "checkpoint_test_files.hpp"

namespace afc::tuning {
namespace {

using test::first_lines;
using test::read_text;
using test::same_bits;
using test::ScratchDir;
using test::write_text;

int line_count(const std::string& text) {
  int n = 0;
  for (char c : text)
    n += c == '\n';
  return n;
}

void expect_identical_searches(const SearchResult& a, const SearchResult& b) {
  ASSERT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.best_values.size(), b.best_values.size());
  for (std::size_t i = 0; i < a.best_values.size(); ++i)
    EXPECT_TRUE(same_bits(a.best_values[i], b.best_values[i])) << "parameter " << i;
  EXPECT_TRUE(same_bits(a.best_cost, b.best_cost));
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_TRUE(same_bits(a.history[k].cost, b.history[k].cost) ||
                (std::isnan(a.history[k].cost) && std::isnan(b.history[k].cost)))
        << "evaluation " << k + 1;
    EXPECT_TRUE(same_bits(a.history[k].best_cost, b.history[k].best_cost) ||
                (std::isnan(a.history[k].best_cost) && std::isnan(b.history[k].best_cost)))
        << "evaluation " << k + 1;
    EXPECT_EQ(a.history[k].values, b.history[k].values) << "evaluation " << k + 1;
  }
}

std::vector<TunableParameter> bowl_parameters() {
  return {{"gain", 0.1, 10.0, Scale::kLog},
          {"offset", -1.0, 1.0, Scale::kLinear},
          {"rate", 1.0, 1000.0, Scale::kLog}};
}
const std::vector<double> kBowlStart = {1.0, 0.0, 10.0};

// A smooth bowl with its minimum at (2, 0.3, 40), and its gradient in physical coordinates.
double backend_bowl(const std::vector<double>& x) {
  const double a = std::log(x[0] / 2.0), b = x[1] - 0.3, c = std::log(x[2] / 40.0);
  return a * a + 3.0 * b * b + c * c + 0.5 * a * c + 0.1 * std::sin(5.0 * b);
}
std::vector<double> bowl_gradient(const std::vector<double>& x) {
  const double a = std::log(x[0] / 2.0), b = x[1] - 0.3, c = std::log(x[2] / 40.0);
  return {(2.0 * a + 0.5 * c) / x[0], 6.0 * b + 0.5 * std::cos(5.0 * b),
          (2.0 * c + 0.5 * a) / x[2]};
}

// Calls of the user's functions, counted.
struct Counted {
  int costs = 0, gradients = 0, constraints = 0, residuals = 0;
};

// Raises `flag` at the `at`-th call it is told of (a signal arriving during that evaluation).
struct StopAt {
  std::atomic<bool>* flag = nullptr;
  int at = 0;
  int calls = 0;
  void call() {
    if (flag != nullptr && ++calls == at)
      flag->store(true);
  }
};

// Ipopt with the constraint offset <= 0.1 (active at the solution), exact or FD gradients.
SearchResult run_ipopt(bool exact, const std::string& log, bool resume, Counted& n,
                       StopAt* stop = nullptr) {
  IpoptOptions o;
  if (stop != nullptr)
    o.stop_requested = stop->flag;
  o.max_evaluations = 400;
  o.checkpoint.path = log;
  o.checkpoint.resume = resume;
  o.checkpoint.source_sha256 = "feed";
  o.constraints.push_back({"offset_cap",
                           [&n](const std::vector<double>& x) {
                             ++n.constraints;
                             return x[1] - 0.1;
                           },
                           {}});
  GradientFunction gradient;
  if (exact) {
    gradient = [&n](const std::vector<double>& x) {
      ++n.gradients;
      return bowl_gradient(x);
    };
  }
  return minimize_ipopt(
      bowl_parameters(), kBowlStart,
      [&n, stop](const std::vector<double>& x) {
        ++n.costs;
        if (stop != nullptr)
          stop->call();
        return backend_bowl(x);
      },
      gradient, o);
}

// Levenberg-Marquardt fitting y = gain exp(-t / rate) + offset at 40 samples.
SearchResult run_least_squares(const std::string& log, bool resume, Counted& n,
                               StopAt* stop = nullptr) {
  LeastSquaresOptions o;
  if (stop != nullptr)
    o.stop_requested = stop->flag;
  o.max_evaluations = 300;
  o.checkpoint.path = log;
  o.checkpoint.resume = resume;
  o.checkpoint.source_sha256 = "feed";
  return minimize_least_squares(
      bowl_parameters(), kBowlStart,
      [&n, stop](const std::vector<double>& x) {
        ++n.residuals;
        if (stop != nullptr)
          stop->call();
        std::vector<double> r(40);
        for (std::size_t k = 0; k < r.size(); ++k) {
          const double t = 2.0 * static_cast<double>(k);
          r[k] = x[0] * std::exp(-t / x[2]) + x[1] - (3.0 * std::exp(-t / 25.0) - 0.2);
        }
        return r;
      },
      o);
}

class GradientBackendResume : public ::testing::TestWithParam<const char*> {
 protected:
  SearchResult run(const std::string& log, bool resume, Counted& n, StopAt* stop = nullptr) const {
    const std::string backend = GetParam();
    if (backend == "ceres_lm")
      return run_least_squares(log, resume, n, stop);
    return run_ipopt(backend == "ipopt", log, resume, n, stop);
  }
};

TEST_P(GradientBackendResume, ResumedFromAnyCutEqualsTheUninterruptedSearchBitForBit) {
  ScratchDir dir(std::string("backend-") + GetParam());
  Counted plain_calls;
  const SearchResult unlogged = run("", false, plain_calls);
  Counted full_calls;
  const SearchResult full = run(dir.file("full.jsonl"), false, full_calls);
  // Logging changes nothing.
  expect_identical_searches(unlogged, full);
  const std::string text = read_text(dir.file("full.jsonl"));
  const int entries = line_count(text) - 1;
  ASSERT_GT(full.evaluations, 10);
  // One entry per call of any function.
  EXPECT_EQ(entries, full_calls.costs + full_calls.gradients + full_calls.constraints +
                         full_calls.residuals);
  EXPECT_EQ(full.replayed_evaluations, 0);

  for (int kept : {0, 1, entries / 3, entries / 2 + 1, entries - 1, entries}) {
    SCOPED_TRACE("kept " + std::to_string(kept) + " of " + std::to_string(entries));
    const std::string cut = dir.file("cut.jsonl");
    std::string head = first_lines(text, kept);
    if (kept < entries)  // a kill in the middle of the next write
      head += text.substr(head.size(), (text.find('\n', head.size()) - head.size()) / 2);
    write_text(cut, head);
    Counted resumed_calls;
    const SearchResult resumed = run(cut, true, resumed_calls);
    expect_identical_searches(full, resumed);
    // The logged calls were answered from the log: only the rest ran.
    EXPECT_EQ(resumed_calls.costs + resumed_calls.gradients + resumed_calls.constraints +
                  resumed_calls.residuals,
              entries - kept);
    // The resumed log is the uninterrupted one but for the elapsed times.
    const std::string again = read_text(cut);
    EXPECT_EQ(line_count(again), entries + 1);
  }
}

// A stop request (SIGINT in afc tune) during the 8th evaluation ends the search between
// iterations, marked interrupted, having called the functions no more than the uninterrupted
// search does up to there; a resume from its log then ends as the uninterrupted search, bit for
// bit.
TEST_P(GradientBackendResume, StopRequestEndsTheSearchAndAResumeFinishesIt) {
  ScratchDir dir(std::string("backend-stop-") + GetParam());
  Counted full_calls;
  const SearchResult full = run("", false, full_calls);
  std::atomic<bool> flag{false};
  StopAt stop{&flag, 8};
  Counted stopped_calls;
  const SearchResult stopped = run(dir.file("stopped.jsonl"), false, stopped_calls, &stop);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.stop_reason, "interrupted");
  EXPECT_GE(stopped.evaluations, 8);
  EXPECT_LT(stopped.evaluations, full.evaluations);
  ASSERT_LE(stopped.history.size(), full.history.size());
  for (std::size_t k = 0; k < stopped.history.size(); ++k)
    EXPECT_EQ(stopped.history[k].values, full.history[k].values) << "evaluation " << k + 1;
  EXPECT_FALSE(full.interrupted);
  Counted resumed_calls;
  const SearchResult resumed = run(dir.file("stopped.jsonl"), true, resumed_calls);
  expect_identical_searches(full, resumed);
  EXPECT_FALSE(resumed.interrupted);
}

INSTANTIATE_TEST_SUITE_P(Backends, GradientBackendResume,
                         ::testing::Values("ipopt", "ipopt_fd", "ceres_lm"));

TEST(GradientBackendCheckpoint, LogOfAnotherSearchOrThatTheSearchLeavesIsRefused) {
  ScratchDir dir("backend-refused");
  Counted n;
  run_ipopt(true, dir.file("ipopt.jsonl"), false, n);
  const std::string text = read_text(dir.file("ipopt.jsonl"));
  // Written with exact gradients: a finite-difference search is another search.
  try {
    run_ipopt(false, dir.file("ipopt.jsonl"), true, n);
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other settings"), std::string::npos) << e.what();
  }
  // A least-squares search does not resume an Ipopt log.
  try {
    run_least_squares(dir.file("ipopt.jsonl"), true, n);
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimiser ipopt"), std::string::npos) << e.what();
  }
  // A logged point the search does not ask for (the second entry's first value changed).
  std::string tampered = first_lines(text, 3);
  const std::size_t second = tampered.find('\n', tampered.find('\n') + 1) + 1;
  const std::size_t value = tampered.find("\"values\":[", second) + 10;
  tampered.insert(value, "1");
  write_text(dir.file("tampered.jsonl"), tampered);
  try {
    run_ipopt(true, dir.file("tampered.jsonl"), true, n);
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("diverges from the log at entry 2"), std::string::npos)
        << e.what();
  }
}

TEST(GradientBackendCheckpoint, NonFiniteValuesReadBackAsTheyWere) {
  CheckpointEntry e;
  e.evaluation = 3;
  e.values = {1.0, -0.0, 2.5};
  e.kind = "residuals";
  e.outputs = {std::nan(""), INFINITY, -INFINITY, 0.1};
  ScratchDir dir("backend-non-finite");
  CheckpointHeader h;
  h.algorithm = "ceres_lm";
  h.max_evaluations = 5;
  h.parameters = bowl_parameters();
  h.initial = kBowlStart;
  h.settings = "x";
  std::string text = checkpoint_header_line(h);
  for (int k = 1; k <= 3; ++k) {
    CheckpointEntry line = e;
    line.evaluation = k;
    if (k == 2) {
      line.kind.clear();
      line.cost = std::nan("");
    }
    text += checkpoint_entry_line(line);
  }
  write_text(dir.file("log.jsonl"), text);
  const CheckpointLog log = read_checkpoint(dir.file("log.jsonl"));
  EXPECT_EQ(log.header.settings, "x");
  EXPECT_EQ(checkpoint_mismatch(log.header, h), "");
  ASSERT_EQ(log.entries.size(), 3u);
  EXPECT_EQ(log.entries[0].kind, "residuals");
  ASSERT_EQ(log.entries[0].outputs.size(), 4u);
  EXPECT_TRUE(std::isnan(log.entries[0].outputs[0]));
  EXPECT_EQ(log.entries[0].outputs[1], INFINITY);
  EXPECT_EQ(log.entries[0].outputs[2], -INFINITY);
  EXPECT_TRUE(same_bits(log.entries[0].outputs[3], 0.1));
  EXPECT_TRUE(same_bits(log.entries[0].values[1], -0.0));
  EXPECT_EQ(log.entries[1].kind, "");
  EXPECT_TRUE(std::isnan(log.entries[1].cost));
}

}  // namespace
}  // namespace afc::tuning

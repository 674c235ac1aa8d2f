// What the gradient-based back ends (minimize_ipopt, minimize_least_squares) share: the checks of
// their box and start, and their checkpoint log: every call they make of the user's functions
// (cost, gradient, residuals, constraints) goes through a CallLog, which appends it to the log
// (checkpoint.hpp) or, on resume, answers it from the log. The back ends are deterministic given
// the same answers, so a resumed search asks for the logged calls in the logged order and then
// continues live where the log ends: its result is the uninterrupted search's, bit for bit.
// (minimize_bounded has its own replay, which also replays its wall-time budget.)
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/checkpoint.hpp"

namespace afc::tuning::detail {

class CallLog {
 public:
  /// No log when options.path is empty; otherwise a new log with `header` at options.path, or,
  /// with options.resume, the old one read, checked against `header` and continued. Throws
  /// io::InputError(path, "checkpoint", reason).
  CallLog(const CheckpointOptions& options, const CheckpointHeader& header);

  /// The cost at `values`: the next logged entry while replaying (it must be a cost entry of the
  /// same values bit for bit, else io::InputError "the search diverges from the log"), else
  /// live(), logged before it is returned. An exception of live() is passed on, nothing logged.
  double cost(const std::vector<double>& values, const std::function<double()>& live);
  /// The same for a vector-valued call of kind `kind` ("gradient", "residuals", ...).
  std::vector<double> outputs(const std::string& kind, const std::vector<double>& values,
                              const std::function<std::vector<double>()>& live);

  /// Cost entries answered from the log so far.
  int replayed_costs() const { return replayed_costs_; }
  /// Entries of any kind answered from the log so far.
  int replayed_calls() const { return static_cast<int>(std::min(next_, replay_.size())); }
  /// Wall time of the search over all sessions (the logged time of the last replayed call plus
  /// this session's live time).
  double elapsed_seconds() const;
  /// Throws io::InputError when the search ended before it had asked for every logged call (it
  /// is not the search the log was written by). Not for a search stopped by an exception.
  void check_log_used_up() const;

 private:
  const CheckpointEntry* next_logged(const std::string& kind, const std::vector<double>& values);
  void append(CheckpointEntry entry);

  std::string path_;
  std::vector<CheckpointEntry> replay_;
  std::size_t next_ = 0;  ///< index of the next call in replay_
  std::optional<CheckpointWriter> writer_;
  int replayed_costs_ = 0;
  double elapsed_before_ = 0.0;
  std::chrono::steady_clock::time_point live_since_;
};

/// Throws std::invalid_argument("parameters...: reason" / "initial...: reason") unless the
/// parameters are valid and `initial` has one value per parameter inside its bounds (what every
/// back end needs of its box and start).
void validate_box_and_start(const std::vector<TunableParameter>& parameters,
                            const std::vector<double>& initial);

/// The number as the header's settings text shows it (17 significant digits).
std::string setting(const std::string& name, double value);
std::string setting(const std::string& name, int value);

}  // namespace afc::tuning::detail

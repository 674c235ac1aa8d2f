// A one-line progress display of a search, for terminals.
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

#include "afc/tuning/bounded_search.hpp"

namespace afc::tuning {

/// Seconds left until the evaluation budget or the time budget ends the search, whichever comes
/// first, at the pace of this session's live evaluations; negative when there is no pace yet (the
/// optimiser may still converge sooner).
double estimated_seconds_left(const SearchProgress& progress);

/// E.g. "afc tune: 23/60 evaluations, best 0.0123457 (feasible), ETA 0:41".
std::string format_progress(const SearchProgress& progress, const std::string& label = "afc tune");

/// Draws format_progress on one terminal line, redrawn in place with '\r' at most once per
/// `min_interval_seconds` (and always for the final report, which ends the line). The caller
/// decides whether `out` is a terminal.
class ProgressLine {
 public:
  explicit ProgressLine(std::ostream& out, double min_interval_seconds = 0.2,
                        std::string label = "afc tune");
  void update(const SearchProgress& progress);

 private:
  std::ostream& out_;
  std::chrono::steady_clock::duration min_interval_;
  std::string label_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
  std::size_t last_width_ = 0;
};

}  // namespace afc::tuning

#include "afc/tuning/progress_line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afc::tuning {
namespace {

std::string clock_text(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

}  // namespace

double estimated_seconds_left(const SearchProgress& p) {
  const int live = p.evaluations - p.replayed;
  double left = -1.0;
  if (live > 0) {
    const int remaining = std::max(0, p.max_evaluations - p.evaluations);
    left = remaining * (p.live_seconds / live);
  }
  if (std::isfinite(p.max_seconds)) {
    const double budget_left = std::max(0.0, p.max_seconds - p.elapsed_seconds);
    left = left < 0.0 ? budget_left : std::min(left, budget_left);
  }
  return left;
}

std::string format_progress(const SearchProgress& p, const std::string& label) {
  std::string text = label + ": " + std::to_string(p.evaluations) + "/" +
                     std::to_string(p.max_evaluations) + " evaluations";
  if (p.replayed > 0)
    text += " (" + std::to_string(p.replayed) + " from the checkpoint)";
  if (p.evaluations > 0) {
    char best[64];
    std::snprintf(best, sizeof best, ", best %.6g (%s)", p.best_cost,
                  p.best_feasible ? "feasible" : "constraints not met");
    text += best;
  }
  if (p.finished) {
    text += ", done in " + clock_text(p.elapsed_seconds);
  } else {
    const double left = estimated_seconds_left(p);
    text += ", ETA " + (left < 0.0 ? std::string("?") : clock_text(left));
  }
  return text;
}

ProgressLine::ProgressLine(std::ostream& out, double min_interval_seconds, std::string label)
    : out_(out),
      min_interval_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(min_interval_seconds))),
      label_(std::move(label)) {}

void ProgressLine::update(const SearchProgress& p) {
  const auto now = std::chrono::steady_clock::now();
  if (!p.finished && drawn_ && now - last_draw_ < min_interval_)
    return;
  std::string text = format_progress(p, label_);
  const std::size_t width = text.size();
  // Blanks over the rest of a longer previous line, instead of a terminal-specific escape.
  if (width < last_width_)
    text.append(last_width_ - width, ' ');
  out_ << '\r' << text;
  if (p.finished)
    out_ << '\n';
  out_.flush();
  last_draw_ = now;
  drawn_ = true;
  last_width_ = width;
}

}  // namespace afc::tuning

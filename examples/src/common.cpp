#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afc::examples::detail {

double duration_option(const io::JsonField& options, const char* key, double fallback) {
  if (!options.has(key))
    return fallback;
  const io::JsonField f = options.at(key);
  const double seconds = f.positive();
  if (seconds > 1e5)
    f.fail("must be at most 100000 s");
  return seconds;
}

std::vector<double> numbers_option(const io::JsonField& options, const char* key,
                                   std::vector<double> fallback, bool (*valid)(double),
                                   const char* reason) {
  const auto f = options.find(key);
  if (!f)
    return fallback;
  std::vector<double> values = f->numbers();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!valid(values[i]))
      f->element(i).fail(reason);
  }
  return values;
}

std::size_t column(const design::Trace& trace, const std::string& name) {
  const auto it = std::find(trace.columns.begin(), trace.columns.end(), name);
  if (it == trace.columns.end())
    throw std::logic_error("reproduction: trace has no column '" + name + "'");
  return static_cast<std::size_t>(it - trace.columns.begin());
}

namespace {
template <typename Reduce>
double reduce(const design::Trace& trace, const std::string& name, double from, double start,
              Reduce f) {
  const std::size_t c = column(trace, name);
  double v = start;
  for (const auto& row : trace.rows) {
    if (row[0] >= from)
      v = f(v, row[c]);
  }
  return v;
}
}  // namespace

double max_abs(const design::Trace& trace, const std::string& name, double from) {
  return reduce(trace, name, from, 0.0,
                [](double a, double b) { return std::max(a, std::abs(b)); });
}
double max_value(const design::Trace& trace, const std::string& name, double from) {
  return reduce(trace, name, from, -std::numeric_limits<double>::infinity(),
                [](double a, double b) { return std::max(a, b); });
}
double min_value(const design::Trace& trace, const std::string& name, double from) {
  return reduce(trace, name, from, std::numeric_limits<double>::infinity(),
                [](double a, double b) { return std::min(a, b); });
}

void append_running_cost(design::Trace& trace, const std::vector<std::string>& errors,
                         const std::string& name) {
  std::vector<std::size_t> cols;
  for (const auto& e : errors)
    cols.push_back(column(trace, e));
  trace.columns.push_back(name);
  double cost = 0.0, previous_t = 0.0, previous_square = 0.0;
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    auto& row = trace.rows[k];
    double square = 0.0;
    for (std::size_t c : cols)
      square += row[c] * row[c];
    if (k > 0)
      cost += 0.25 * (square + previous_square) * (row[0] - previous_t);
    previous_t = row[0];
    previous_square = square;
    row.push_back(cost);
  }
}

std::vector<Curve> per_run(const std::vector<Run>& runs, const std::string& name) {
  std::vector<Curve> curves;
  for (std::size_t i = 0; i < runs.size(); ++i)
    curves.push_back({static_cast<int>(i), name, runs[i].label, 0.0});
  return curves;
}

}  // namespace afc::examples::detail

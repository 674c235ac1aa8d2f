// The two ways the afc command writes a double as text, both exact (the text reads back as the
// same double). One place for each, so that a number means the same wherever it is printed. A
// source file says which it uses (`using number_text::exact;`): the other is then not in scope.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace afc::cli::number_text {

/// %.17g: every digit, the same count for every value (0.1 prints as 0.10000000000000001). For
/// machine-read output whose text is compared across runs: convergence.csv, the tune summary and
/// tables, the CSV exports, the metrics blocks.
inline std::string exact(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

/// The shortest of %.15g, %.16g, %.17g that reads back as `v` (0.1, not 0.10000000000000001).
/// For text a person reads and edits: `afc design` and the config templates it prints.
inline std::string shortest_exact(double v) {
  char buffer[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v)
      break;
  }
  return buffer;
}

}  // namespace afc::cli::number_text

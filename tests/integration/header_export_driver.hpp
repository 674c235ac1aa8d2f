// The input sequence of the header-export test. Both the test (stepping controllers loaded from
// frozen files) and the program it compiles against the generated headers include this file, so
// both run the same code. Standard library only: the program sees nothing but Eigen and
// runtime/include besides.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace afc_header_export {

/// Steps `step(x, r, u)` `steps` times with smooth deterministic inputs (x_i and r_j sinusoids of
/// different frequencies and phases) and returns every u in hex-float, one line per step. The
/// angles are formed in integer arithmetic and each value is one product of a sine, so no
/// compiler option can change them.
template <typename Step>
std::string drive(Step&& step, int states, int references, int inputs, int steps) {
  std::vector<double> x(static_cast<std::size_t>(states)), r(static_cast<std::size_t>(references)),
      u(static_cast<std::size_t>(inputs));
  std::string text;
  char value[48];
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < states; ++i) {
      const long angle = (static_cast<long>(k) * (11 + 4 * i) + 700 * i) % 1000000;
      x[static_cast<std::size_t>(i)] = 0.2 * std::sin(static_cast<double>(angle) * 1e-3);
    }
    for (int j = 0; j < references; ++j) {
      const long angle = (static_cast<long>(k) * (17 + 3 * j) + 300 * j) % 1000000;
      r[static_cast<std::size_t>(j)] = 0.1 * std::cos(static_cast<double>(angle) * 1e-3);
    }
    step(x.data(), r.data(), u.data());
    for (int l = 0; l < inputs; ++l) {
      std::snprintf(value, sizeof value, "%a%c", u[static_cast<std::size_t>(l)],
                    l + 1 < inputs ? ' ' : '\n');
      text += value;
    }
  }
  return text;
}

}  // namespace afc_header_export

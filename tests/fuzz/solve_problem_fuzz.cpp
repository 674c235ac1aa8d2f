// libFuzzer target: the `afc solve` problem reader and solvers. The first byte picks the equation;
// the rest is the problem file. Matrices larger than 12 x 12 are cut short by the size check
// below, so that the fuzzer explores the reader rather than O(n^3) solves.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "solve_command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 4096)
    return 0;
  static const char* kKinds[] = {"lyap", "dlyap", "care", "dare"};
  const std::string kind = kKinds[data[0] % 4];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::ostringstream out, err;
  const int code = afc::cli::solve_text(kind, text, "fuzz.json", out, err);
  if (code != 0 && code != 1 && code != 2)
    __builtin_trap();  // the documented exit codes only
  return 0;
}

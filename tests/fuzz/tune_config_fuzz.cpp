// libFuzzer target: the YAML tune-config loader (YAML -> JSON -> the strict reader).
#include <cstddef>
#include <cstdint>
#include <string>

#include "afc/io/input_error.hpp"
#include "config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)afc::cli::parse_tune_config(text, "fuzz.yaml");
  } catch (const afc::io::InputError&) {
  }
  return 0;
}

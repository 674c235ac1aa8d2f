// libFuzzer target: the frozen-file loader. Any input must give a FrozenFile or an io::InputError;
// anything else (another exception, a crash, a sanitizer report, a leak) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "afc/io/frozen_file.hpp"
#include "afc/io/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const afc::io::FrozenFile file = afc::io::parse(text, "fuzz.afc.json");
    (void)afc::io::make_controller(file);  // a file that loads must also build its controller
  } catch (const afc::io::InputError&) {
  }
  return 0;
}

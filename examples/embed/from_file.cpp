// The controller loaded at start-up: load_frozen_file checks the checksum, the schema and the
// certificate (and throws with the field and reason otherwise); step() itself never allocates.
#include <cstdio>
#include <exception>

#include "afc/io/frozen_file.hpp"
#include "control_loop.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: embed_from_file PARAMS.afc.json\n");
    return 2;
  }
  try {
    const afc::io::FrozenFile file = afc::io::load_frozen_file(argv[1]);
    const auto& params = afc::io::parameters<afc::runtime::GpRobustFnnParams>(file, argv[1]);
    afc::runtime::GpRobustFnnController<double> controller(params);
    return embed::run(controller, params.sample_time, 20000);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

// Writes the frozen base files of the bad-input catalogue that `afc tune` cannot produce (schemes
// other than gp_robust_fnn): base/hybrid_petri_fnn.afc.json and base/observer_it2_fnn.afc.json.
// Build and run by hand (the files are committed):
//   cmake --build build --target bad_input_make_base_files
//   ./build/tests/bad_input_make_base_files tests/bad_input/base
// base/gp_robust_fnn.afc.json comes from `afc tune tests/bad_input/base/tune.yaml`.
#include <Eigen/Core>
#include <cstdio>
#include <string>

#include "afc/examples/paper_parameters.hpp"
#include "afc/io/frozen_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  // Seed 002 case 1 (one output, 5 x 5 grid, 25 rules).
  afc::io::FrozenFile hybrid = afc::io::freeze(afc::examples::seed002_case1_params(0.3));
  hybrid.provenance = {{"note", "bad-input base: examples::seed002_case1_params(0.3)"}};
  afc::io::save_frozen_file(dir + "/hybrid_petri_fnn.afc.json", hybrid);
  // Seed 001 Example 2 with 2 sets per pair (two channels, 12 f-rules and 4 g-rules each).
  afc::io::FrozenFile observer =
      afc::io::freeze(afc::examples::seed001_example2_params(2), Eigen::Matrix2d::Identity(),
                      Eigen::Matrix2d::Identity());
  observer.provenance = {{"note", "bad-input base: examples::seed001_example2_params(2)"}};
  afc::io::save_frozen_file(dir + "/observer_it2_fnn.afc.json", observer);
  return 0;
}

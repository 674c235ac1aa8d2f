// The controller compiled in: the parameters come from the generated header, nothing is parsed
// or read at run time. Only Eigen and afc's runtime headers are needed.
#include AFC_CONTROLLER_HEADER

#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "control_loop.hpp"

int main() {
  const afc::runtime::GpRobustFnnParams params = afc_frozen_controller();
  afc::runtime::GpRobustFnnController<double> controller(params);
  return embed::run(controller, params.sample_time, 20000);
}

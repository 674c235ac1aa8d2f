#include "afc/design/plants/plant.hpp"

#include <stdexcept>

namespace afc::design {

CompanionPlant::CompanionPlant(std::vector<int> relative_degrees, int inputs)
    : degrees_(std::move(relative_degrees)), inputs_(inputs), states_(0) {
  if (degrees_.empty() || inputs_ < 1)
    throw std::invalid_argument("companion plant: needs outputs and inputs");
  for (int r : degrees_) {
    if (r < 1)
      throw std::invalid_argument("companion plant: relative degrees must be >= 1");
    states_ += r;
  }
  if (degrees_.size() > 16 || degrees_.size() * static_cast<std::size_t>(inputs_) > 64) {
    throw std::invalid_argument("companion plant: at most 16 outputs and 64 gain entries");
  }
}

void CompanionPlant::derivative(const double* x, const PlantInput& in, double* dx) const {
  const int p = output_count(), m = inputs_;
  // Fixed buffers (sizes checked in the constructor): no allocation in the simulation loop.
  double f[16], g[64];
  drift(in.t, x, f);
  input_gain(in.t, x, g);
  int offset = 0;
  for (int i = 0; i < p; ++i) {
    const int r = degrees_[static_cast<std::size_t>(i)];
    for (int k = 0; k + 1 < r; ++k)
      dx[offset + k] = x[offset + k + 1];
    double top = f[i] + (in.d ? in.d[i] : 0.0);
    for (int j = 0; j < m; ++j)
      top += g[i * m + j] * in.u[j];
    dx[offset + r - 1] = top;
    offset += r;
  }
}

}  // namespace afc::design

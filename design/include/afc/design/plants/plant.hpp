// Plant models for simulation, and the (block-)companion form the seeds' controllers assume.
#pragma once

#include <vector>

namespace afc::design {

/// What drives a plant at one instant.
struct PlantInput {
  double t = 0.0;
  const double* u = nullptr;  ///< input_dimension() control inputs
  const double* d = nullptr;  ///< disturbance_dimension() disturbances (nullptr: none)
  /// x(t - h_j) for each delay h_j of Plant::delays() (nullptr when the plant has none).
  const double* const* delayed = nullptr;
};

/// x' = F(t, x, x(t - h_1), ..., u, d).
class Plant {
 public:
  virtual ~Plant() = default;
  virtual int state_dimension() const = 0;
  virtual int input_dimension() const { return 1; }
  virtual int disturbance_dimension() const { return input_dimension(); }
  /// State delays h_j > 0 the right-hand side reads (empty for ordinary ODEs).
  virtual std::vector<double> delays() const { return {}; }
  /// Writes x' into dx (state_dimension() entries).
  virtual void derivative(const double* x, const PlantInput& in, double* dx) const = 0;
};

/// Block-companion (Brunovsky) form with p outputs of relative degrees r_i (seeds 000-004):
///   x = [y_1, y_1', ..., y_1^(r_1 - 1), y_2, ...],   y_i^(r_i) = F_i(t, x) + sum_j G_ij(t, x) u_j
///   + d_i.
/// F and G are exposed for model-based baselines (feedback linearisation, computed torque).
class CompanionPlant : public Plant {
 public:
  explicit CompanionPlant(std::vector<int> relative_degrees, int inputs);

  int state_dimension() const override { return states_; }
  int input_dimension() const override { return inputs_; }
  int disturbance_dimension() const override { return static_cast<int>(degrees_.size()); }
  const std::vector<int>& relative_degrees() const { return degrees_; }
  int output_count() const { return static_cast<int>(degrees_.size()); }

  /// F(t, x): output_count() values.
  virtual void drift(double t, const double* x, double* f) const = 0;
  /// G(t, x): output_count() x input_dimension(), row-major.
  virtual void input_gain(double t, const double* x, double* g) const = 0;

  void derivative(const double* x, const PlantInput& in, double* dx) const override;

 private:
  std::vector<int> degrees_;
  int inputs_;
  int states_;
};

/// SISO companion form x_n' = f(x) + g(x) u + d, with scalar f and g.
class SisoCompanionPlant : public CompanionPlant {
 public:
  explicit SisoCompanionPlant(int order) : CompanionPlant({order}, 1) {}
  virtual double f(const double* x) const = 0;
  virtual double g(const double* x) const = 0;

  void drift(double, const double* x, double* out) const final { out[0] = f(x); }
  void input_gain(double, const double* x, double* out) const final { out[0] = g(x); }
};

}  // namespace afc::design

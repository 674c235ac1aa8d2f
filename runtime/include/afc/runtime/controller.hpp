// The type-erased controller facade: one interface for every scheme, as embedded on a target.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>

namespace afc::runtime {

/// Array sizes of Controller::step().
struct ControllerShape {
  int states = 0;  ///< measured values x
  /// reference values r (for companion-form schemes r, r', ..., r^{(n)} of each output in turn)
  int references = 0;
  int inputs = 0;  ///< control inputs u
};

/// Owns one scheme object. Construction (from a scheme object, or io::make_controller from a frozen
/// file) is the only place that allocates; reset() and step() are noexcept and allocation-free
/// when the scheme's are.
class Controller {
 public:
  Controller() = default;

  /// Wraps a scheme that provides `step(const double* x, const double* r)` returning its single
  /// input, `reset()` and `faults()`. `shape` gives the array sizes.
  template <typename Scheme>
  static Controller from_siso(std::string name, Scheme scheme, ControllerShape shape) {
    Controller c;
    c.name_ = std::move(name);
    c.shape_ = shape;
    c.impl_ = std::make_unique<SisoModel<Scheme>>(std::move(scheme));
    return c;
  }

  /// Wraps a scheme that provides `void step(const double* x, const double* r, double* u)`
  /// writing shape.inputs values, `reset()` and `faults()`. `shape` gives the array sizes.
  template <typename Scheme>
  static Controller from_mimo(std::string name, Scheme scheme, ControllerShape shape) {
    Controller c;
    c.name_ = std::move(name);
    c.shape_ = shape;
    c.impl_ = std::make_unique<MimoModel<Scheme>>(std::move(scheme));
    return c;
  }

  bool valid() const { return impl_ != nullptr; }
  const std::string& scheme() const { return name_; }
  const ControllerShape& shape() const { return shape_; }

  /// Back to the initial adaptive state.
  void reset() noexcept { impl_->reset(); }
  /// One control period: reads shape().states values of x and shape().references of r, writes
  /// shape().inputs values of u. See faults() for what happened.
  void step(const double* x, const double* r, double* u) noexcept { impl_->step(x, r, u); }
  /// FaultFlag bits of the last step (faults.hpp).
  std::uint32_t faults() const noexcept { return impl_->faults(); }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual void reset() noexcept = 0;
    virtual void step(const double* x, const double* r, double* u) noexcept = 0;
    virtual std::uint32_t faults() const noexcept = 0;
  };
  template <typename Scheme>
  struct SisoModel final : Concept {
    explicit SisoModel(Scheme s) : scheme(std::move(s)) {}
    void reset() noexcept override { scheme.reset(); }
    void step(const double* x, const double* r, double* u) noexcept override {
      u[0] = scheme.step(x, r);
    }
    std::uint32_t faults() const noexcept override { return scheme.faults(); }
    Scheme scheme;
  };
  template <typename Scheme>
  struct MimoModel final : Concept {
    explicit MimoModel(Scheme s) : scheme(std::move(s)) {}
    void reset() noexcept override { scheme.reset(); }
    void step(const double* x, const double* r, double* u) noexcept override {
      scheme.step(x, r, u);
    }
    std::uint32_t faults() const noexcept override { return scheme.faults(); }
    Scheme scheme;
  };

  std::string name_;
  ControllerShape shape_;
  std::unique_ptr<Concept> impl_;
};

}  // namespace afc::runtime

// A companion-form plant whose F_i(t, x) and G_ij(t, x) are expressions the user writes (in a YAML
// config, say), compiled once to muparser bytecode. muparser stays out of this header.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/plants/plant.hpp"

namespace afc::design {

/// What defines an EquationPlant: the block-companion structure of CompanionPlant,
///   y_i^(r_i) = F_i(t, x) + sum_j G_ij(t, x) u_j + d_i,
/// with each F_i and G_ij an expression over the state names, the named constants and t.
///
/// Expressions use muparser's syntax: + - * / ^ (power), unary minus, comparisons, && ||, the
/// conditional c ? a : b, the functions sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh
/// exp ln log (natural) log2 log10 sqrt abs sign rint min max sum avg, and the constants _pi, _e
/// (also `pi` unless a state or constant takes that name). Assignment ('=') is refused: an
/// expression cannot change the state.
struct EquationPlantSpec {
  std::vector<int> relative_degrees{2};  ///< r_i; n = sum r_i states, p = size outputs
  int inputs = 1;                        ///< m
  /// n names, in state order; empty means x1, ..., xn. Identifiers ([A-Za-z_][A-Za-z0-9_]*),
  /// distinct from each other, from the constants, from t and from muparser's function names.
  std::vector<std::string> state_names;
  /// Named constants (folded into the bytecode at compilation): finite values, identifiers as
  /// above.
  std::vector<std::pair<std::string, double>> constants;
  std::vector<std::string> drift;       ///< p expressions F_i
  std::vector<std::string> input_gain;  ///< p m expressions G_ij, row-major
};

/// CompanionPlant with user-written equations.
///
/// Error fields: a bad spec throws std::invalid_argument("FIELD: reason") with FIELD one of
/// "f", "g" (single-input single-output) or "f[i]", "g[i][j]" (0-based), "states[k]",
/// "constants.NAME", "relative_degrees", "inputs", e.g.
///   "f: unknown name 'x3' at position 4"   (positions count characters from 1).
///
/// Evaluation and threads: a muparser parser evaluates its bytecode on a stack it owns and reads
/// the variables through pointers bound at compilation, so one parser cannot serve two threads
/// at once. Plants are shared as std::shared_ptr<const Plant> (the tuner runs cases on several
/// threads), so the plant owns a small pool of compiled evaluators, each with its own variable
/// storage; a call to derivative() takes a free one with an atomic flag, copies x and t into it,
/// evaluates and gives it back. The first evaluator is compiled in the constructor (so the
/// single-threaded path never allocates), the others on first use by a concurrent caller (that
/// call allocates once); beyond kEvaluatorSlots concurrent callers a call compiles a private
/// evaluator (correct, but it allocates). Every evaluator runs the same bytecode, so results do
/// not depend on which one served a call.
class EquationPlant final : public CompanionPlant {
 public:
  static constexpr int kEvaluatorSlots = 8;

  /// Compiles every expression. Throws std::invalid_argument as described above.
  explicit EquationPlant(EquationPlantSpec spec);
  ~EquationPlant() override;
  EquationPlant(const EquationPlant&) = delete;
  EquationPlant& operator=(const EquationPlant&) = delete;

  void drift(double t, const double* x, double* f) const override;
  void input_gain(double t, const double* x, double* g) const override;
  /// One evaluation of all F_i and G_ij, composed as CompanionPlant::derivative does (the same
  /// arithmetic, so an equation plant equal to a built-in one gives the same trajectory up to the
  /// rounding of the expressions themselves). Does not allocate (see the class comment).
  void derivative(const double* x, const PlantInput& in, double* dx) const override;

  /// The spec as given, with state_names filled in (x1, ..., xn when it was empty).
  const EquationPlantSpec& spec() const { return spec_; }
  /// The field name of expression F_i / G_ij in error messages ("f" or "f[i]", "g" or "g[i][j]").
  std::string drift_field(int i) const;
  std::string input_gain_field(int i, int j) const;

 private:
  class Evaluator;
  struct alignas(64) Slot {  // one cache line each: threads taking different slots do not contend
    std::atomic<bool> busy{false};
    std::unique_ptr<Evaluator> evaluator;
  };

  // Runs every expression at (t, x): f gets p values, g gets p m (either may be null).
  void evaluate(double t, const double* x, double* f, double* g) const;

  EquationPlantSpec spec_;
  mutable std::array<Slot, kEvaluatorSlots> slots_;
};

}  // namespace afc::design

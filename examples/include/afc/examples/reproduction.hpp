// The papers' simulation examples as runnable reproductions: each runs its scenarios with the
// paper's values (and the specs' resolutions for what the paper leaves out), returns the traces,
// the figures to draw from them and the numbers to compare with the paper.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/sim/scenario.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/json_field.hpp"

namespace afc::examples {

/// One simulated case (e.g. "alpha = 0.3", "u_M = 150"): its trace (columns as the simulator
/// writes them, or the reproduction's own) and metrics.
struct Run {
  std::string label;
  design::Trace trace;
  design::Metrics metrics;
  /// The parameters the run's controller started from, when it is one of the registered schemes
  /// (absent for loops that are not, e.g. seed 000's drift): the report draws the bounds they
  /// carry (input bound u_M, output limit, projection bounds zeta m_theta) on the run's figures.
  std::optional<io::SchemeParams> scheme;
};

/// One curve of a figure: `column` of run `run` (or a constant line when run < 0, at `level`).
struct Curve {
  int run = 0;
  std::string column;
  std::string title;
  double level = 0.0;
};

struct Figure {
  std::string file;   ///< e.g. "tracking.png"
  std::string title;  ///< the paper's figure it corresponds to
  std::string y_label;
  std::vector<Curve> curves;
};

/// How a finding is checked against the paper: within `tolerance` of the paper's value, or on the
/// paper's side of a bound it prints (a figure's axis, u_M) with `tolerance` of slack. kNone: the
/// paper prints nothing to check against, or a value afc cannot reproduce for a stated reason
/// (the finding's note and docs/reproductions.md say which).
struct Check {
  enum class Kind { kNone, kNear, kAtMost, kAtLeast };
  Kind kind = Kind::kNone;
  double target = 0.0;
  double tolerance = 0.0;

  static Check near(double target, double tolerance) { return {Kind::kNear, target, tolerance}; }
  static Check at_most(double bound, double tolerance = 0.0) {
    return {Kind::kAtMost, bound, tolerance};
  }
  static Check at_least(double bound, double tolerance = 0.0) {
    return {Kind::kAtLeast, bound, tolerance};
  }
  bool checked() const { return kind != Kind::kNone; }
  /// False for NaN; true for every value when not checked.
  bool passes(double value) const;
  /// The condition on afc's value, e.g. "|afc - 1.35727| <= 1.36e-06", "<= 150", ">= -150"; "-"
  /// when not checked.
  std::string condition() const;
};

/// A number afc measured, next to what the paper prints (or "-" when it prints nothing).
struct Finding {
  Finding() = default;
  Finding(std::string name_, double value_, std::string paper_, std::string note_,
          Check check_ = {})
      : name(std::move(name_)),
        value(value_),
        paper(std::move(paper_)),
        note(std::move(note_)),
        check(check_) {}

  std::string name;
  double value = 0.0;
  std::string paper;
  std::string note;
  Check check;
};

struct ReproductionResult {
  std::vector<Run> runs;
  std::vector<Figure> figures;
  std::vector<Finding> findings;
};

struct Reproduction {
  std::string name;   ///< e.g. "seed004_two_link_robot"
  std::string paper;  ///< e.g. "Song et al. 2020 (seed 004), Section 5"
  std::string summary;
  /// Runs it. `options` is the `options` object of the example's config (may be empty); unknown
  /// keys and bad values raise io::InputError naming the field.
  std::function<ReproductionResult(const io::JsonField& options)> run;
};

/// Every registered reproduction, in seed order.
const std::vector<Reproduction>& reproductions();
/// Throws std::invalid_argument listing the known names when `name` is not one of them.
const Reproduction& find_reproduction(const std::string& name);

}  // namespace afc::examples

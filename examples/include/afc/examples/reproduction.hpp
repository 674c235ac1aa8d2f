// The papers' simulation examples as runnable reproductions: each runs its scenarios with the
// paper's values (and the specs' resolutions for what the paper leaves out), returns the traces,
// the figures to draw from them and the numbers to compare with the paper.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "afc/design/sim/scenario.hpp"
#include "afc/io/json_field.hpp"

namespace afc::examples {

/// One simulated case (e.g. "alpha = 0.3", "u_M = 150"): its trace (columns as the simulator
/// writes them, or the reproduction's own) and metrics.
struct Run {
  std::string label;
  design::Trace trace;
  design::Metrics metrics;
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

/// A number afc measured, next to what the paper prints (or "-" when it prints nothing).
struct Finding {
  std::string name;
  double value = 0.0;
  std::string paper;
  std::string note;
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

// afc report DIR: the report page of an `afc tune` output directory, drawn again from the files the
// run left there (after a run without --report, or to restyle an old one).
#pragma once

#include <ostream>
#include <string>

namespace afc::cli {

/// Reads DIR/params.afc.json (verified on load), DIR/trace.csv, and when present
/// DIR/convergence.csv, DIR/trace_paper.csv (a seed example's paper run, drawn dashed) and
/// DIR/summary.txt; draws the figures (SVG and PNG) and writes OUT/report.html (OUT = DIR when
/// empty). Throws io::InputError naming the file when one is missing or malformed. Returns the
/// page's path.
std::string report_tune_directory(const std::string& dir, const std::string& out_dir,
                                  std::ostream& log);

}  // namespace afc::cli

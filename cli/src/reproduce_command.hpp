// afc reproduce CONFIG --out DIR: runs one of the papers' examples (afc::examples) and writes its
// traces, the paper-versus-afc numbers and the figures.
#pragma once

#include <ostream>
#include <string>

namespace afc::cli {

/// CONFIG is YAML: `format: afc-reproduce`, `version: 1`, `reproduction: NAME` and an optional
/// `options` object for that reproduction. Everything is computed before anything is written;
/// then DIR receives run<k>.csv (one per case), findings.json, summary.txt and, with `plots`,
/// the PNG figures. With `report` also the figures of every closed-loop run (DIR/run<k>/*.svg,
/// .png: tracking, error, control with its bound, parameter norms with the projection bounds)
/// and DIR/report.html: the findings checked against the paper (value, paper, condition,
/// pass/fail) and every figure. Throws io::InputError for bad input (nothing written). Returns 0
/// once every case has run: a case that diverged, or a check that fails, is one of the findings
/// (summary.txt and the report mark it).
int run_reproduce(const std::string& config_path, const std::string& out_dir, bool plots,
                  bool report, std::ostream& log);

/// The names and one-line summaries of the registered reproductions.
std::string list_reproductions();

}  // namespace afc::cli

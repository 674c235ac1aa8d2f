// `afc export --format csv`: a frozen controller as plain tables for other tools (spreadsheets,
// pandas, MATLAB's readtable). Layout in docs/frozen-file.md ("Export as CSV").
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "afc/io/frozen_file.hpp"

namespace afc::cli {

/// One CSV table: its file name and its text.
struct CsvTable {
  std::string file_name;
  std::string text;
};

/// The tables of `frozen`, every number with 17 significant digits (so it parses back to the same
/// double):
///   rules.csv       one row per rule of a full-grid rule base (gp_robust_fnn,
///                   mimo_regularised_fuzzy, hybrid_petri_fnn): rule, then per input its set index,
///                   centre and width, then the rule's initial consequents;
///   parameters.csv  every other value of the file's sample_time, dimensions, controller and
///                   certificate sections in long form: name,row,column,value (the gains, P and Q,
///                   rates, bounds, options; a scalar has row 0 and column 0, a vector's entries
///                   are rows, a matrix's are rows and columns).
std::vector<CsvTable> csv_tables(const io::FrozenFile& frozen);

/// Writes csv_tables(frozen) into the directory `out` (created when missing) atomically, one file
/// per table, and returns the paths written. Throws io::InputError(source, "--out", reason) when
/// `out` exists and is not a directory, or is empty.
std::vector<std::string> write_csv_tables(const io::FrozenFile& frozen, const std::string& source,
                                          const std::string& out);

}  // namespace afc::cli

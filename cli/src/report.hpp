// The HTML report of `afc tune --report` and `afc simulate --report`: one self-contained page
// (figures embedded as data: URIs, no external resources) with the summary table.
#pragma once

#include <string>
#include <vector>

#include "plots.hpp"

namespace afc::cli {

/// The summary table: a header row and rows of cells (plain text; the page escapes it).
struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// The element of the page that its inline script fills in on load, e.g.
/// "figures: 5 of 5 shown; errors: none".
inline constexpr const char* kReportStatusId = "afc-report-status";

/// Writes DIR/report.html atomically: `title`, the summary table, each figure (its first SVG
/// path if it has one, else its first PNG, embedded base64) with its caption, and `details` as
/// preformatted text (e.g. summary.txt). The page's script checks on load that every figure
/// decoded with a non-zero size and writes the count, and any script error, into the element
/// with id kReportStatusId. Returns the path written. Throws io::InputError when a figure file
/// cannot be read or the page cannot be written.
std::string write_html_report(const std::string& directory, const std::string& title,
                              const ReportTable& summary, const std::vector<Figure>& figures,
                              const std::string& details = "");

/// Text with &, <, >, " and ' replaced by their character references.
std::string html_escaped(const std::string& text);

/// RFC 4648 base64 (with padding).
std::string base64_encoded(const std::string& bytes);

}  // namespace afc::cli

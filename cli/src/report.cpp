#include "report.hpp"

#include <filesystem>
#include <sstream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"

namespace afc::cli {
namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The file a figure is shown from: vector (SVG) when drawn, else its PNG.
std::string shown_path(const Figure& f) {
  for (const auto& p : f.paths) {
    if (ends_with(p, ".svg"))
      return p;
  }
  for (const auto& p : f.paths) {
    if (ends_with(p, ".png"))
      return p;
  }
  throw io::InputError(f.name, "figure", "has no SVG or PNG file");
}

std::string data_uri(const std::string& path) {
  const std::string mime = ends_with(path, ".svg") ? "image/svg+xml" : "image/png";
  return "data:" + mime + ";base64," + base64_encoded(io::read_file(path));
}

// Runs on load: every figure's image must have decoded with a non-zero size. Script errors (and
// images that fail to load, seen in the capture phase) are recorded from the first line of the
// page on, so that the status says why when something broke.
constexpr const char* kErrorRecorder = R"(<script>
window.afcReportErrors = [];
window.onerror = function (message, source, line) {
  window.afcReportErrors.push(String(message) + (line ? ' (line ' + line + ')' : ''));
};
window.addEventListener('error', function (event) {
  if (event.target && event.target.tagName === 'IMG')
    window.afcReportErrors.push('image failed to load: ' + event.target.alt);
}, true);
</script>
)";

constexpr const char* kFigureCheck = R"(<script>
window.addEventListener('load', function () {
  var figures = document.querySelectorAll('figure[data-figure]');
  var shown = 0;
  figures.forEach(function (figure) {
    var image = figure.querySelector('img');
    var ok = image !== null && image.complete && image.naturalWidth > 0 &&
             image.getBoundingClientRect().height > 0;
    figure.setAttribute('data-shown', ok ? 'yes' : 'no');
    if (ok)
      shown += 1;
    else
      window.afcReportErrors.push('figure not shown: ' + figure.getAttribute('data-figure'));
  });
  var errors = window.afcReportErrors;
  document.getElementById('afc-report-status').textContent =
      'figures: ' + shown + ' of ' + figures.length + ' shown; errors: ' +
      (errors.length === 0 ? 'none' : errors.join('; '));
});
</script>
)";

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left;
         font-variant-numeric: tabular-nums; }
th { background: #eee; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.95em; color: #444; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
#afc-report-status { font-size: 0.9em; color: #555; }
</style>
)";

}  // namespace

std::string html_escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64_encoded(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2)
      v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string write_html_report(const std::string& directory, const std::string& title,
                              const ReportTable& summary, const std::vector<Figure>& figures,
                              const std::string& details) {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>" << html_escaped(title) << "</title>\n"
       << kErrorRecorder << kStyle << "</head>\n<body>\n"
       << "<h1>" << html_escaped(title) << "</h1>\n"
       << "<p id=\"" << kReportStatusId << "\">figures: not checked (the page's script did not "
       << "run)</p>\n<h2>Summary</h2>\n<table>\n<thead><tr>";
  for (const auto& h : summary.header)
    page << "<th>" << html_escaped(h) << "</th>";
  page << "</tr></thead>\n<tbody>\n";
  for (const auto& row : summary.rows) {
    page << "<tr>";
    for (const auto& cell : row)
      page << "<td>" << html_escaped(cell) << "</td>";
    page << "</tr>\n";
  }
  page << "</tbody>\n</table>\n<p>Figures:</p>\n<ul id=\"afc-report-figures\">\n";
  for (const Figure& f : figures) {
    page << "<li><a href=\"#fig-" << html_escaped(f.name) << "\">" << html_escaped(f.name)
         << "</a>: " << html_escaped(f.caption) << "</li>\n";
  }
  page << "</ul>\n";
  for (const Figure& f : figures) {
    const std::string path = shown_path(f);
    page << "<figure id=\"fig-" << html_escaped(f.name) << "\" data-figure=\""
         << html_escaped(f.name) << "\">\n<img alt=\"" << html_escaped(f.name) << "\" src=\""
         << data_uri(path) << "\">\n<figcaption>" << html_escaped(f.caption) << " ("
         << html_escaped(std::filesystem::path(path).filename().string())
         << ")</figcaption>\n</figure>\n";
  }
  if (!details.empty()) {
    page << "<h2>Details</h2>\n<pre>" << html_escaped(details) << "</pre>\n";
  }
  page << kFigureCheck << "</body>\n</html>\n";
  const std::string path = (std::filesystem::path(directory) / "report.html").string();
  io::write_file_atomically(path, page.str());
  return path;
}

}  // namespace afc::cli

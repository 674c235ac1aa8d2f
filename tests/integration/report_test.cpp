// The HTML report (`afc tune --report`, `afc simulate --report`): a self-contained page that a
// browser loads without errors and on which every figure is shown. The page is rendered by
// headless Chromium (Debian's `chromium`); the page's own script writes what it saw into
// #afc-report-status, which --dump-dom returns.
#include "report.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <set>

#include "afc/io/atomic_file.hpp"
#include "integration/test_support.hpp"

namespace afc::cli {
namespace {

namespace fs = std::filesystem;

const char* const kChromium = "/usr/bin/chromium";

// The figures a reader of the papers expects from a tuning run.
const std::set<std::string> kTuneFigures = {"tracking", "error", "control", "parameters",
                                            "convergence"};

// afc tune of quick_tune.yaml with a 3-evaluation budget (and `extra_args`) into SCRATCH/out.
test::ScratchTune tiny_tune(const test::ScratchDir& scratch, const std::string& extra_args = "") {
  return test::tune_in_scratch(
      scratch,
      test::with_max_evaluations(io::read_file(test::source_path("tests/data/quick_tune.yaml")), 3),
      extra_args);
}

// True when the test may run the browser; skips (outside CI) or fails (in CI) otherwise.
bool chromium_available() {
  if (fs::exists(kChromium))
    return true;
  return false;
}

// The DOM after load, as headless Chromium serialises it (its own profile in the scratch dir).
std::string rendered_dom(const fs::path& page, const test::ScratchDir& scratch) {
  const fs::path dom = scratch.path() / "dom.html", log = scratch.path() / "chromium.log";
  const std::string command = std::string("timeout 120 ") + kChromium +
                              " --headless=new --no-sandbox --disable-gpu --no-first-run"
                              " --user-data-dir='" +
                              (scratch.path() / "chromium-profile").string() +
                              "' --dump-dom 'file://" + page.string() + "' > '" + dom.string() +
                              "' 2> '" + log.string() + "'";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command << "\n" << test::read_text(log);
  return test::read_text(dom);
}

// Every figure the page lists in its summary (<ul id="afc-report-figures">).
std::set<std::string> listed_figures(const std::string& html) {
  std::set<std::string> names;
  const std::size_t begin = html.find("<ul id=\"afc-report-figures\">");
  const std::size_t end = html.find("</ul>", begin);
  if (begin == std::string::npos || end == std::string::npos)
    return names;
  const std::string list = html.substr(begin, end - begin);
  const std::regex link("href=\"#fig-([a-z0-9_]+)\"");
  for (std::sregex_iterator it(list.begin(), list.end(), link), last; it != last; ++it)
    names.insert((*it)[1]);
  return names;
}

// The page loads nothing: every src is a data: URI, every href a fragment, and there is no link,
// frame or CSS url(). (A plain scan: the data: URIs are too long for std::regex.)
void expect_self_contained(const std::string& html) {
  for (const std::string attribute : {" src=\"", " href=\""}) {
    for (std::size_t at = html.find(attribute); at != std::string::npos;
         at = html.find(attribute, at + 1)) {
      const std::string value = html.substr(at + attribute.size(), 40);
      if (attribute == " src=\"")
        EXPECT_EQ(value.rfind("data:image/", 0), 0u) << value;
      else
        EXPECT_EQ(value.rfind("#", 0), 0u) << value;
    }
  }
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<iframe"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
}

// The opening tag that starts with `start` (empty when absent).
std::string opening_tag(const std::string& html, const std::string& start) {
  const std::size_t at = html.find(start);
  if (at == std::string::npos)
    return "";
  return html.substr(at, html.find('>', at) - at + 1);
}

// Renders the page and checks the page's verdict: every listed figure shown, no error.
void expect_every_figure_shown(const fs::path& page, const std::set<std::string>& expected,
                               const test::ScratchDir& scratch) {
  if (!chromium_available()) {
    if (std::getenv("CI") != nullptr)
      FAIL() << kChromium << " is missing (Debian package chromium, scripts/packages.txt)";
    GTEST_SKIP() << kChromium << " is not installed (apt-get install chromium)";
  }
  const std::set<std::string> listed = listed_figures(test::read_text(page));
  for (const auto& name : expected)
    EXPECT_TRUE(listed.count(name)) << name << " is not listed in the summary";
  const std::string dom = rendered_dom(page, scratch);
  const std::size_t at = dom.find("<p id=\"afc-report-status\">");
  ASSERT_NE(at, std::string::npos) << dom.substr(0, 2000);
  const std::string line = dom.substr(at, dom.find("</p>", at) - at);
  std::smatch status;
  ASSERT_TRUE(std::regex_search(line, status,
                                std::regex("figures: ([0-9]+) of ([0-9]+) shown; errors: (.*)$")))
      << "no status written by the page's script: " << line;
  EXPECT_EQ(status[3].str(), "none");
  EXPECT_EQ(std::stoul(status[1].str()), listed.size());
  EXPECT_EQ(std::stoul(status[2].str()), listed.size());
  for (const auto& name : listed) {
    const std::string tag = opening_tag(dom, "<figure id=\"fig-" + name + "\"");
    EXPECT_NE(tag.find("data-shown=\"yes\""), std::string::npos) << name << ": " << tag;
  }
}

TEST(Report, TuneReportIsSelfContainedAndShowsEveryFigure) {
  const test::ScratchDir scratch("report-tune");
  const test::ScratchTune tune = tiny_tune(scratch, "--report");
  ASSERT_EQ(tune.result.exit_code, 0) << tune.result.out << tune.result.err;
  const fs::path& out = tune.out;
  for (const auto& name : kTuneFigures) {
    EXPECT_TRUE(fs::exists(out / (name + ".svg"))) << name;
    EXPECT_TRUE(fs::exists(out / (name + ".png"))) << name;
  }
  const fs::path page = out / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string html = test::read_text(page);
  expect_self_contained(html);
  EXPECT_EQ(listed_figures(html), kTuneFigures);
  // The bounds the figures must show: the projection bounds zeta m_theta = 2 * (30, 30, 30, 15)
  // of quick_tune.yaml on the parameter figure.
  const std::string parameters_svg = test::read_text(out / "parameters.svg");
  for (const char* bound : {"= 60", "= 30"})
    EXPECT_NE(parameters_svg.find(bound), std::string::npos) << bound;
  expect_every_figure_shown(page, kTuneFigures, scratch);
}

TEST(Report, SimulateReportOfTheTunedFileShowsEveryFigure) {
  const test::ScratchDir scratch("report-simulate");
  const test::ScratchTune tune = tiny_tune(scratch);
  ASSERT_EQ(tune.result.exit_code, 0) << tune.result.err;
  const fs::path& out = tune.out;
  const fs::path report = scratch.path() / "replay";
  const test::CommandResult r = test::run_afc(
      "simulate '" + (out / "params.afc.json").string() + "' --report '" + report.string() + "'",
      scratch);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path page = report / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string html = test::read_text(page);
  expect_self_contained(html);
  // A replay has no search: no convergence figure.
  const std::set<std::string> replay_figures = {"tracking", "error", "control", "parameters"};
  EXPECT_EQ(listed_figures(html), replay_figures);
  expect_every_figure_shown(page, replay_figures, scratch);
}

// The row of the findings table whose first cell is `finding` (empty when absent).
std::string table_row(const std::string& html, const std::string& finding) {
  const std::size_t at = html.find("<tr><td>" + finding + "</td>");
  return at == std::string::npos ? "" : html.substr(at, html.find("</tr>", at) - at);
}

// afc reproduce --report on the quickest example folder's config with a report (seed 001's
// flexible joint, one 40 s run: ~2.5 s): the run's tracking, error, control and parameter figures,
// the paper's figure layout, and the checks against the paper as a table.
TEST(Report, ReproduceReportShowsTheRunsFiguresAndThePaperChecks) {
  const test::ScratchDir scratch("report-reproduce");
  const fs::path out = scratch.path() / "out";
  const test::CommandResult r = test::run_afc(
      "reproduce '" + test::source_path("examples/seed001_flexible_joint/reproduce.yaml") +
          "' --out '" + out.string() + "' --report",
      scratch);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path page = out / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string html = test::read_text(page);
  expect_self_contained(html);
  const std::set<std::string> expected = {"run1_tracking",   "run1_error",      "run1_control",
                                          "run1_parameters", "paper_tracking",  "paper_error",
                                          "paper_control",   "paper_parameters"};
  EXPECT_EQ(listed_figures(html), expected);
  for (const char* figure : {"tracking", "error", "control", "parameters"}) {
    EXPECT_TRUE(fs::exists(out / "run1" / (std::string(figure) + ".svg"))) << figure;
    EXPECT_TRUE(fs::exists(out / "run1" / (std::string(figure) + ".png"))) << figure;
  }
  // The table: afc's value, the paper's, the condition and the verdict. After the first second
  // |u| stays inside Fig. 5's axis (500); the overall peak is the high-gain observer's peaking in
  // the first samples (K_o up to 3.9e5, docs/reproductions.md) and fails that bound.
  EXPECT_NE(table_row(html, "diverged").find("<td>0</td><td>= 0</td><td>pass</td>"),
            std::string::npos)
      << table_row(html, "diverged");
  const std::string after_first_second = table_row(html, "max |u| for t &gt;= 1 s");
  EXPECT_NE(after_first_second.find("<td>&lt;= 500</td><td>pass</td>"), std::string::npos)
      << after_first_second;
  EXPECT_NE(table_row(html, "max |u|").find("<td>&lt;= 500</td><td>FAIL</td>"), std::string::npos)
      << table_row(html, "max |u|");
  EXPECT_NE(table_row(html, "max |e| for t &gt;= 10 s").find("<td>not checked</td>"),
            std::string::npos);
  expect_every_figure_shown(page, expected, scratch);
}

TEST(Report, TextIsEscapedAndBase64MatchesRfc4648) {
  EXPECT_EQ(html_escaped("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  // RFC 4648, section 10.
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors)
    EXPECT_EQ(base64_encoded(plain), encoded) << plain;
  EXPECT_EQ(base64_encoded(std::string("\xff\x00\x80", 3)), "/wCA");
}

}  // namespace
}  // namespace afc::cli

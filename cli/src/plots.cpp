#include "plots.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace afc::cli {
namespace {

bool has_column(const std::vector<std::string>& columns, const std::string& name) {
  for (const auto& c : columns) {
    if (c == name)
      return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> write_plots(const std::string& trace_csv, const std::string& directory,
                                     const std::vector<std::string>& columns,
                                     const std::vector<double>& parameter_bounds,
                                     const std::string& title) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw std::runtime_error(
        "plots: gnuplot is not installed (Debian package gnuplot-nox; scripts/setup.sh installs "
        "it)");
  }
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  std::ostringstream script;
  script << "set datafile separator ','\nset terminal pngcairo size 1000,420 font ',10'\n"
         << "set key autotitle columnhead\nset grid\nset xlabel 't [s]'\n";
  auto figure = [&](const std::string& file, const std::string& heading, const std::string& plot) {
    const std::string path = (fs::path(directory) / file).string();
    script << "set output '" << path << "'\nset title '" << title << ": " << heading
           << "' noenhanced\n"
           << plot << "\n";
    written.push_back(path);
  };
  const std::string data = "'" + trace_csv + "'";
  figure("tracking.png", "tracking",
         "plot " + data + " using 't':'x1' with lines lw 1.5 title 'x_1', " + data +
             " using 't':'r' with lines dt 2 lw 1.5 title 'r'");
  figure("error.png", "tracking error",
         "plot " + data + " using 't':'e' with lines title 'e = r - x_1'");
  figure("control.png", "control input", "plot " + data + " using 't':'u' with lines title 'u'");
  if (has_column(columns, "theta0_norm")) {
    std::ostringstream plot;
    plot << "plot ";
    for (std::size_t k = 0; k < parameter_bounds.size(); ++k) {
      plot << (k ? ", " : "") << data << " using 't':'theta" << k
           << "_norm' with lines title '||theta_" << k << "||'";
    }
    for (std::size_t k = 0; k < parameter_bounds.size(); ++k) {
      plot << ", " << parameter_bounds[k] << " with lines dt 3 lc " << k + 1 << " title 'zeta m_"
           << k << "'";
    }
    figure("parameters.png", "parameter norms and projection bounds", plot.str());
  }
  const std::string script_path =
      (fs::path(directory) / (".afc-plots-" + std::to_string(::getpid()) + ".gp")).string();
  std::ofstream(script_path) << script.str();
  const int status = std::system(("gnuplot '" + script_path + "' 2>&1").c_str());
  fs::remove(script_path);
  if (status != 0)
    throw std::runtime_error("plots: gnuplot failed (exit status " + std::to_string(status) + ")");
  return written;
}

}  // namespace afc::cli

// afc: design, tune, freeze and run adaptive fuzzy(-neural) controllers.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/fll_export.hpp"
#include "afc/io/header_export.hpp"
#include "afc/io/input_error.hpp"
#include "commands.hpp"
#include "example_tune_command.hpp"
#include "list_command.hpp"
#include "reproduce_command.hpp"
#include "solve_command.hpp"

namespace {

// SIGINT and SIGTERM during `afc tune` only raise these flags (lock-free atomics are
// async-signal-safe); the search stops after the evaluation in progress, the best so far is written
// as usual and the exit code is 128 + the signal (130, 143). The handler is reset by its first
// signal, so a second one ends afc at once (the checkpoint log stays valid).
std::atomic<bool> g_stop_requested{false};
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void request_stop(int signal) {
  g_stop_signal.store(signal);
  g_stop_requested.store(true);
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A seed example's tune file (format afc-tune-example): the registered target, staged search.
int run_example_tune(const std::string& config, const std::string& out, bool resume) {
  afc::cli::ExampleTuneOptions options;
  options.resume = resume;
  options.stop_requested = &g_stop_requested;
  if (::isatty(STDERR_FILENO))
    options.progress = &std::cerr;
  install_stop_handlers();
  const afc::cli::ExampleTuneRun run =
      afc::cli::tune_example_to_directory(config, out, std::cout, options);
  const int signal = g_stop_signal.load();
  if (signal == 0)
    return afc::cli::kExitOk;
  std::cout.flush();
  std::cerr << "afc tune: stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
            << "; wrote the best so far to " << run.params_path << "; continue with --resume\n";
  return 128 + signal;
}

int run_tune(const std::string& config, const std::string& out, bool plots, bool resume) {
  if (afc::cli::is_example_tune_config(afc::io::read_file(config)))
    return run_example_tune(config, out, resume);
  afc::cli::TuneOptions options;
  options.plots = plots;
  options.resume = resume;
  options.stop_requested = &g_stop_requested;
  if (::isatty(STDERR_FILENO))
    options.progress = &std::cerr;
  install_stop_handlers();
  const afc::cli::TuneRun run = afc::cli::tune_to_directory(config, out, std::cout, options);
  const int signal = g_stop_signal.load();
  if (signal == 0)
    return afc::cli::kExitOk;
  std::cout.flush();
  std::cerr << "afc tune: stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM") << " after "
            << run.outcome.search.evaluations << " evaluations; wrote the best so far to "
            << run.params_path << "; continue with --resume\n";
  return 128 + signal;
}

int run_simulate(const std::string& params, const std::string& trace_path) {
  const afc::cli::Replay replay = afc::cli::replay_frozen_file(params, !trace_path.empty());
  std::cout << "afc simulate: " << params << " (scheme " << replay.frozen.scheme << ", "
            << afc::io::parameters<afc::runtime::GpRobustFnnParams>(replay.frozen).rule_count()
            << " rules)\n"
            << afc::cli::format_metrics(replay.result.metrics, replay.cost);
  if (!trace_path.empty()) {
    afc::io::write_file_atomically(trace_path, replay.result.trace.to_csv());
    std::cout << "wrote " << trace_path << "\n";
  }
  return replay.result.metrics.diverged ? afc::cli::kExitFailure : afc::cli::kExitOk;
}

// Loading is the verification (checksum, schema, ranges, recomputed certificate); this prints what
// was checked, with the recomputed figures.
int run_verify(const std::string& params) {
  const afc::io::FrozenFile f = afc::io::load_frozen_file(params);
  std::printf("%s: ok\n", params.c_str());
  std::printf("  format: afc-params version %d, scheme %s\n", afc::io::kFrozenVersion,
              f.scheme.c_str());
  std::printf("  checksum: %s (matches the contents)\n",
              afc::io::to_json(f)["checksum"].get<std::string>().c_str());
  if (f.scheme != "gp_robust_fnn") {
    std::printf(
        "  keys, dimensions, ranges and the %s certificate checked on load\n"
        "    (docs/frozen-file.md)\n",
        f.scheme.c_str());
    return afc::cli::kExitOk;
  }
  const auto& c = afc::io::parameters<afc::runtime::GpRobustFnnParams>(f);
  const auto& certificate = std::get<afc::io::Certificate>(f.certificate);
  const double residual = afc::io::lyapunov_relative_residual(c.kappa, c.lyapunov_p, c.lyapunov_q);
  std::printf("  dimensions: order %d, %zu inputs, %zu rules, sample time %.17g s\n", c.order,
              c.partitions.size(), c.rule_count(), c.sample_time);
  std::printf(
      "  certificate (recomputed): P and Q symmetric positive definite, relative residual of\n"
      "    Lambda^T P + P Lambda + Q = 0: %.3e (stored %.3e), lambda_min(P) stored %.6g\n",
      residual, certificate.relative_residual, certificate.p_min_eigenvalue);
  std::printf("  initial consequents inside zeta * m_theta: yes (zeta = %g)\n", c.zeta);
  return afc::cli::kExitOk;
}

int run_export(const std::string& params, const std::string& format, const std::string& out,
               const std::string& name) {
  if (format != "cpp-header" && format != "fll") {
    throw afc::io::InputError(params, "--format",
                              "unknown format '" + format + "' (known: cpp-header, fll)");
  }
  const afc::io::FrozenFile frozen = afc::io::load_frozen_file(params);
  std::string header;
  try {
    header = format == "fll" ? afc::io::export_fll(frozen, name)
                             : afc::io::export_cpp_header(frozen, name);
  } catch (const std::invalid_argument& e) {
    throw afc::io::InputError(params, format == "fll" ? "scheme" : "--name", e.what());
  }
  if (out.empty()) {
    std::cout << header;
  } else {
    afc::io::write_file_atomically(out, header);
  }
  return afc::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"afc: design, tune, freeze and run adaptive fuzzy(-neural) controllers"};
  app.require_subcommand(1);

  std::string config, out = "out";
  CLI::App* tune = app.add_subcommand(
      "tune",
      "Autotune a controller on simulated scenarios and freeze it.\n"
      "Writes OUT/params.afc.json (the frozen controller with its certificate), OUT/trace.csv\n"
      "(the best run), OUT/convergence.csv and OUT/summary.txt, and logs every evaluation in\n"
      "OUT/checkpoint.jsonl. SIGINT or SIGTERM stops the search after the evaluation in progress,\n"
      "writes the best so far and exits with 130 or 143.\n"
      "Example: afc tune examples/seed000_pendulum/tune.yaml --out out");
  tune->add_option("config", config, "tuning configuration (YAML, format afc-tune)")->required();
  tune->add_option("--out", out, "output directory (created if missing)");
  bool plots = false;
  tune->add_flag("--plots", plots,
                 "also draw tracking.png, error.png, control.png, parameters.png (gnuplot)");
  bool resume = false;
  tune->add_flag("--resume", resume,
                 "continue the run logged in OUT/checkpoint.jsonl (same config); the result is\n"
                 "the one an uninterrupted run gives");

  std::string params, trace;
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Replay a frozen controller on the scenario it was tuned on and print its metrics.\n"
      "Example: afc simulate out/params.afc.json --trace replay.csv");
  simulate->add_option("params", params, "frozen parameter file (*.afc.json)")->required();
  simulate->add_option("--trace", trace, "also write the replay's trace as CSV");

  std::string equation, problem;
  CLI::App* solve = app.add_subcommand(
      "solve",
      "Solve one matrix equation and print the solution with its diagnostics as JSON.\n"
      "  lyap   A^T X + X A + Q = 0          (needs A, Q)\n"
      "  dlyap  A^T X A - X + Q = 0          (needs A, Q)\n"
      "  care   A^T X + X A - X G X + Q = 0  (needs A, Q and B, R with G = B R^-1 B^T, or G)\n"
      "  dare   A^T X A - X - A^T X B (R + B^T X B)^-1 B^T X A + Q = 0  (needs A, B, Q, R)\n"
      "PROBLEM is a JSON object of matrices given as arrays of rows.\n"
      "Example: afc solve care problem.json   with   {\"A\": [[0, 1], [-100, -20]], \"B\": [[0], "
      "[1]],\n"
      "         \"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}\n"
      "Exit code 0: solved; 1: no (stabilising) solution; 2: bad input.");
  solve->add_option("equation", equation, "lyap, dlyap, care or dare")->required();
  solve->add_option("problem", problem, "the problem file (JSON)")->required();

  std::string verify_params;
  CLI::App* verify = app.add_subcommand(
      "verify",
      "Re-check a frozen file: checksum, schema, dimensions, ranges, and the Lyapunov certificate\n"
      "recomputed from P, Q and kappa. Exit code 0 when sound, 2 with the reason otherwise.\n"
      "Example: afc verify out/params.afc.json");
  verify->add_option("params", verify_params, "frozen parameter file (*.afc.json)")->required();

  std::string export_params, export_format = "cpp-header", export_out,
                             export_name = "afc_frozen_controller";
  CLI::App* exporter = app.add_subcommand(
      "export",
      "Export a frozen controller for a target without a JSON parser.\n"
      "  cpp-header: a header defining a function that returns the controller's parameters\n"
      "              (bit-identical to loading the file), for any scheme; construct the\n"
      "              scheme's controller from it, e.g. "
      "afc::runtime::GpRobustFnnController<double>.\n"
      "  fll:        the Takagi-Sugeno rule base (Gaussian sets, constant consequents) as a\n"
      "              fuzzylite engine, for gp_robust_fnn and mimo_regularised_fuzzy.\n"
      "Example: afc export out/params.afc.json --format cpp-header --out controller.hpp\n"
      "         afc export out/params.afc.json --format fll --out controller.fll");
  exporter->add_option("params", export_params, "frozen parameter file (*.afc.json)")->required();
  exporter->add_option("--format", export_format,
                       "cpp-header (the controller as C++), or fll (its Takagi-Sugeno rule base "
                       "as a fuzzylite engine; gp_robust_fnn, mimo_regularised_fuzzy)");
  exporter->add_option("--out", export_out, "output file (default: standard output)");
  exporter->add_option("--name", export_name, "name of the generated function (a C++ identifier)");

  std::string reproduce_config, reproduce_out = "out";
  bool reproduce_plots = false, reproduce_list = false;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "Run one of the papers' simulation examples and compare with the paper.\n"
      "CONFIG (YAML, format afc-reproduce) names the reproduction and its options; each\n"
      "examples/seed*/reproduce.yaml is one. Writes OUT/run<k>.csv (one per case), "
      "OUT/findings.json\n"
      "(afc's numbers next to the paper's), OUT/summary.txt and, with --plots, the figures.\n"
      "Example: afc reproduce examples/seed004_two_link_robot/reproduce.yaml --out out/seed004 "
      "--plots\n"
      "         afc reproduce --list");
  reproduce->add_option("config", reproduce_config, "reproduction configuration (YAML)");
  reproduce->add_option("--out", reproduce_out, "output directory (created if missing)");
  reproduce->add_flag("--plots", reproduce_plots, "also draw the paper's figures as PNG (gnuplot)");
  reproduce->add_flag("--list", reproduce_list, "list the registered reproductions");

  CLI::App* list = app.add_subcommand(
      "list",
      "List the registered schemes, the plants, the optimisers and the reproductions.\n"
      "Example: afc list");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? afc::cli::kExitOk : afc::cli::kExitBadInput;
  }
  try {
    if (*tune)
      return run_tune(config, out, plots, resume);
    if (*simulate)
      return run_simulate(params, trace);
    if (*solve)
      return afc::cli::run_solve(equation, problem, std::cout, std::cerr);
    if (*verify)
      return run_verify(verify_params);
    if (*exporter)
      return run_export(export_params, export_format, export_out, export_name);
    if (*list) {
      std::cout << afc::cli::list_everything();
      return afc::cli::kExitOk;
    }
    if (*reproduce) {
      if (reproduce_list) {
        std::cout << afc::cli::list_reproductions();
        return afc::cli::kExitOk;
      }
      if (reproduce_config.empty()) {
        std::cerr << "error: reproduce: give a CONFIG file (or --list)\n";
        return afc::cli::kExitBadInput;
      }
      return afc::cli::run_reproduce(reproduce_config, reproduce_out, reproduce_plots, std::cout);
    }
  } catch (const afc::io::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return afc::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return afc::cli::kExitFailure;
  }
  return afc::cli::kExitFailure;
}

// afc: design, tune, freeze and run adaptive fuzzy(-neural) controllers.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/fll_export.hpp"
#include "afc/io/header_export.hpp"
#include "afc/io/input_error.hpp"
#include "afc/runtime/math/companion.hpp"
#include "commands.hpp"
#include "csv_export.hpp"
#include "design_command.hpp"
#include "example_tune_command.hpp"
#include "list_command.hpp"
#include "report_command.hpp"
#include "reproduce_command.hpp"
#include "scheme_config.hpp"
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

// A target-based tune run (a seed example's tune file, or an afc-tune config of a scheme other
// than gp_robust_fnn): `tune` writes the directory with the options given; SIGINT/SIGTERM stop it
// with the best so far written, exit 128 + signal.
template <typename TuneToDirectory>
int run_target_tune(bool plots, bool report, bool resume, TuneToDirectory tune) {
  afc::cli::ExampleTuneOptions options;
  options.resume = resume;
  options.plots = plots;
  options.report = report;
  options.stop_requested = &g_stop_requested;
  if (::isatty(STDERR_FILENO))
    options.progress = &std::cerr;
  install_stop_handlers();
  const afc::cli::ExampleTuneRun run = tune(options);
  const int signal = g_stop_signal.load();
  if (signal == 0)
    return afc::cli::kExitOk;
  std::cout.flush();
  std::cerr << "afc tune: stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
            << "; wrote the best so far to " << run.params_path << "; continue with --resume\n";
  return 128 + signal;
}

// A seed example's tune file (format afc-tune-example): the registered target, staged search.
int run_example_tune(const std::string& config, const std::string& out, bool plots, bool report,
                     bool resume) {
  return run_target_tune(plots, report, resume, [&](const afc::cli::ExampleTuneOptions& options) {
    return afc::cli::tune_example_to_directory(config, out, std::cout, options);
  });
}

// An afc-tune config of a scheme frozen as given (scheme_config.hpp): its target, one search.
int run_scheme_tune(const afc::cli::TuneConfig& config, const std::string& out, bool plots,
                    bool report, bool resume) {
  return run_target_tune(plots, report, resume, [&](const afc::cli::ExampleTuneOptions& options) {
    return afc::cli::tune_scheme_config_to_directory(config, out, std::cout, options);
  });
}

int run_tune(const std::string& config, const std::string& out, bool plots, bool report,
             bool resume) {
  if (afc::cli::is_example_tune_config(afc::io::read_file(config)))
    return run_example_tune(config, out, plots, report, resume);
  if (const afc::cli::TuneConfig read = afc::cli::load_tune_config(config);
      read.scheme != "gp_robust_fnn")
    return run_scheme_tune(read, out, plots, report, resume);
  afc::cli::TuneOptions options;
  options.plots = plots;
  options.report = report;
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

int run_simulate(const std::string& params, const std::string& trace_path,
                 const std::string& report_dir) {
  const afc::cli::Replay replay =
      afc::cli::replay_frozen_file(params, !trace_path.empty() || !report_dir.empty());
  std::cout << "afc simulate: " << params << " (scheme " << replay.frozen.scheme;
  if (replay.frozen.scenario.contains("example")) {
    std::cout << ", example " << replay.frozen.scenario["example"].get<std::string>() << ", case "
              << replay.frozen.scenario["case"].get<std::string>();
  } else if (replay.frozen.scheme == "gp_robust_fnn") {
    std::cout << ", "
              << afc::io::parameters<afc::runtime::GpRobustFnnParams>(replay.frozen).rule_count()
              << " rules";
  }
  std::cout << ")\n" << afc::cli::format_metrics(replay.result.metrics, replay.cost);
  if (!trace_path.empty()) {
    afc::io::write_file_atomically(trace_path, replay.result.trace.to_csv());
    std::cout << "wrote " << trace_path << "\n";
  }
  if (!report_dir.empty())
    afc::cli::write_replay_report(params, replay, report_dir, std::cout);
  return replay.result.metrics.diverged ? afc::cli::kExitFailure : afc::cli::kExitOk;
}

// The largest alpha with Lambda^T P + P Lambda + 2 alpha P <= 0 for the file's own P: half the
// smallest generalised eigenvalue of (W, P) with W = -(Lambda^T P + P Lambda), recomputed from
// kappa and P (not from the stored Q). Positive exactly when P certifies Lambda as Hurwitz.
double certified_decay_rate(const Eigen::VectorXd& kappa, const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd lambda = afc::runtime::companion_matrix(kappa);
  const Eigen::MatrixXd w = -(lambda.transpose() * p + p * lambda);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pencil(0.5 * (w + w.transpose()),
                                                                         p, Eigen::EigenvaluesOnly);
  return 0.5 * pencil.eigenvalues().minCoeff();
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
  std::printf(
      "  LMI margin (recomputed): Lambda^T P + P Lambda + 2 alpha P <= 0 holds up to alpha = "
      "%.10g\n"
      "    (e^T P e decays at least like e^(-2 alpha t) on the nominal error dynamics)\n",
      certified_decay_rate(c.kappa, c.lyapunov_p));
  std::printf("  initial consequents inside zeta * m_theta: yes (zeta = %g)\n", c.zeta);
  return afc::cli::kExitOk;
}

int run_export(const std::string& params, const std::string& format, const std::string& out,
               const std::string& name) {
  if (format != "cpp-header" && format != "fll" && format != "csv") {
    throw afc::io::InputError(params, "--format",
                              "unknown format '" + format + "' (known: cpp-header, fll, csv)");
  }
  const afc::io::FrozenFile frozen = afc::io::load_frozen_file(params);
  if (format == "csv") {
    for (const std::string& path : afc::cli::write_csv_tables(frozen, params, out))
      std::cout << "wrote " << path << "\n";
    return afc::cli::kExitOk;
  }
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
      "CONFIG is an afc-tune config (docs/config.md; `afc design --print-defaults` prints\n"
      "one with every field, `--scheme NAME` one for any of the five schemes) or a seed\n"
      "example's tune file (format afc-tune-example, examples/*/tune.yaml). Configs of the\n"
      "schemes other than gp_robust_fnn, and tune files, log each stage in\n"
      "OUT/checkpoint-stageK.jsonl and write OUT/trace_start.csv (trace_paper.csv) as well.\n"
      "tuning.algorithm (afc list): an NLopt algorithm, ipopt_fd or ceres_lm for every scheme;\n"
      "ipopt (exact gradients) for gp_robust_fnn only.\n"
      "Exit code 0: tuned; 1: failure; 2: bad input (error: FILE:LINE:COLUMN: FIELD: reason).\n"
      "Example: afc tune examples/seed000_pendulum/tune.yaml --out out");
  tune->add_option("config", config, "tuning configuration (YAML, format afc-tune)")->required();
  tune->add_option("--out", out, "output directory (created if missing)");
  bool plots = false;
  tune->add_flag("--plots", plots,
                 "also draw tracking.png, error.png, control.png, parameters.png,\n"
                 "convergence.png (gnuplot)");
  bool report = false;
  tune->add_flag("--report", report,
                 "also draw the figures as SVG and PNG and write OUT/report.html, one\n"
                 "self-contained page with the summary table and every figure");
  bool resume = false;
  tune->add_flag("--resume", resume,
                 "continue the run logged in OUT/checkpoint.jsonl (same config); the result is\n"
                 "the one an uninterrupted run gives");

  std::string params, trace;
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Replay a frozen controller on the scenario it was tuned on and print its metrics.\n"
      "PARAMS is a frozen file written by afc tune or afc design: a file tuned or designed from\n"
      "an afc-tune config (any scheme) replays on the plant and scenario it carries; a seed\n"
      "example's file (any scheme) on its example's case 0 with the values it records, after\n"
      "checking they give exactly the file's controller.\n"
      "Exit code 0: the replay finished; 1: it diverged; 2: bad input.\n"
      "Example: afc simulate out/params.afc.json --trace replay.csv");
  simulate->add_option("params", params, "frozen parameter file (*.afc.json)")->required();
  simulate->add_option("--trace", trace, "also write the replay's trace as CSV");
  std::string simulate_report;
  simulate->add_option("--report", simulate_report,
                       "also write DIR/trace.csv, the figures (SVG, PNG) and DIR/report.html");

  std::string equation, problem;
  CLI::App* solve = app.add_subcommand(
      "solve",
      "Solve one matrix equation and print the solution with its diagnostics as JSON.\n"
      "  lyap   A^T X + X A + Q = 0          (needs A, Q)\n"
      "  dlyap  A^T X A - X + Q = 0          (needs A, Q)\n"
      "  care   A^T X + X A - X G X + Q = 0  (needs A, Q and B, R with G = B R^-1 B^T, or G)\n"
      "  dare   A^T X A - X - A^T X B (R + B^T X B)^-1 B^T X A + Q = 0  (needs A, B, Q, R)\n"
      "PROBLEM is a JSON object of matrices given as arrays of rows. The output holds X, its\n"
      "relative residual and diagnostics, the method (bartels-stewart, schur, doubling or qz,\n"
      "+newton when refined) and the fallback taken, if any (docs/user-guide.md).\n"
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
      "recomputed from P, Q and kappa, with the LMI decay margin of P (the largest alpha with\n"
      "Lambda^T P + P Lambda + 2 alpha P <= 0). Exit code 0 when sound, 2 with the reason\n"
      "otherwise.\n"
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
      "  csv:        tables for other tools, written into the directory --out: rules.csv (one\n"
      "              row per rule: sets, centres, widths, consequents) and parameters.csv\n"
      "              (name,row,column,value: gains, P, rates, bounds; docs/frozen-file.md).\n"
      "Example: afc export out/params.afc.json --format cpp-header --out controller.hpp\n"
      "         afc export out/params.afc.json --format fll --out controller.fll\n"
      "         afc export out/params.afc.json --format csv --out tables\n"
      "Exit code 0: exported; 2: bad input (the file is verified first).");
  exporter->add_option("params", export_params, "frozen parameter file (*.afc.json)")->required();
  exporter->add_option("--format", export_format,
                       "cpp-header (the controller as C++), fll (its Takagi-Sugeno rule base "
                       "as a fuzzylite engine; gp_robust_fnn, mimo_regularised_fuzzy), or csv "
                       "(tables)");
  exporter->add_option("--out", export_out,
                       "output file (default: standard output); for csv, the directory (needed)");
  exporter->add_option("--name", export_name, "name of the generated function (a C++ identifier)");

  std::string reproduce_config, reproduce_out = "out";
  bool reproduce_plots = false, reproduce_report = false, reproduce_list = false;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "Run one of the papers' simulation examples and compare with the paper.\n"
      "CONFIG (YAML, format afc-reproduce) names the reproduction and its options; each\n"
      "examples/seed*/reproduce.yaml is one. Writes OUT/run<k>.csv (one per case), "
      "OUT/findings.json\n"
      "(afc's numbers next to the paper's, checked where the paper prints a number or bound),\n"
      "OUT/summary.txt and, with --plots, the figures; --report adds every run's figures and\n"
      "OUT/report.html (the checks as a table, pass/fail, and every figure; docs/reports.md).\n"
      "Example: afc reproduce examples/seed004_two_link_robot/reproduce.yaml --out out/seed004 "
      "--report\n"
      "         afc reproduce --list\n"
      "Exit code 0: ran (a diverged case or a failed check is a finding, listed in the\n"
      "summary); 1: failure; 2: bad input.");
  reproduce->add_option("config", reproduce_config, "reproduction configuration (YAML)");
  reproduce->add_option("--out", reproduce_out, "output directory (created if missing)");
  reproduce->add_flag("--plots", reproduce_plots, "also draw the paper's figures as PNG (gnuplot)");
  reproduce->add_flag("--report", reproduce_report,
                      "also draw every run's figures (SVG, PNG) and write OUT/report.html");
  reproduce->add_flag("--list", reproduce_list, "list the registered reproductions");

  std::string report_dir, report_out;
  CLI::App* report_command = app.add_subcommand(
      "report",
      "Draw the report of an afc tune output directory again from the files the run left there\n"
      "(params.afc.json, trace.csv and, when present, convergence.csv, trace_paper.csv or\n"
      "trace_start.csv, summary.txt): the figures as SVG and PNG (tracking, error, control input "
      "with its bound,\n"
      "parameter norms with the projection bounds, convergence) and one self-contained\n"
      "report.html. Writes into DIR unless --out names another directory.\n"
      "Exit code 0: written; 1: gnuplot failed; 2: bad input (missing or malformed files).\n"
      "Example: afc tune examples/seed000_pendulum/tune.yaml --out out && afc report out");
  report_command->add_option("dir", report_dir, "the --out directory of an afc tune run")
      ->required();
  report_command->add_option("--out", report_out, "write the figures and page here instead");

  CLI::App* list = app.add_subcommand(
      "list",
      "List the registered schemes, the plants, the optimisers (NLopt's derivative-free ones,\n"
      "ipopt, ipopt_fd, ceres_lm) with their parameters, the seed tuning examples with their\n"
      "parameters and the reproductions, on standard output. No input. Exit code 0.\n"
      "Example: afc list");

  std::string design_config, design_out = "out", design_scheme = "gp_robust_fnn";
  bool design_print_defaults = false;
  CLI::App* design = app.add_subcommand(
      "design",
      "Design and freeze a controller without tuning it.\n"
      "CONFIG is an afc-tune config: the controller is designed exactly as configured (kappa\n"
      "from the poles, P from Lambda^T P + P Lambda + Q = 0, the certificate); or a seed\n"
      "example's tune file (afc-tune-example): the paper's values are frozen; for the other\n"
      "schemes (mimo_regularised_fuzzy, observer_it2_fnn, hybrid_petri_fnn, hinf_tracking)\n"
      "the configured controller is frozen with its derived parts (Pc, Po, bt_p) computed.\n"
      "Writes OUT/params.afc.json and prints the design summary (kappa, the poles, Q, P,\n"
      "lambda_min(P) and the relative residual; the certificate for the other schemes).\n"
      "--print-defaults prints an afc-tune config with every field, each with a comment (a\n"
      "valid config to start from); --scheme NAME picks the scheme (the seed example's values).\n"
      "Exit code 0: designed; 1: failure; 2: bad input.\n"
      "Example: afc design examples/seed000_pendulum/tune.yaml --out out/design\n"
      "         afc design --print-defaults > my_tune.yaml\n"
      "         afc design --print-defaults --scheme hybrid_petri_fnn > my_tune.yaml");
  design->add_option("config", design_config, "afc-tune config or seed example tune file (YAML)");
  design->add_option("--out", design_out, "output directory (created if missing)");
  design->add_flag("--print-defaults", design_print_defaults,
                   "print a complete afc-tune config with every field at its default");
  design
      ->add_option("--scheme", design_scheme,
                   "with --print-defaults: the scheme of the printed config (default "
                   "gp_robust_fnn)")
      ->check(CLI::IsMember({"gp_robust_fnn", "mimo_regularised_fuzzy", "observer_it2_fnn",
                             "hybrid_petri_fnn", "hinf_tracking"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? afc::cli::kExitOk : afc::cli::kExitBadInput;
  }
  try {
    if (*tune)
      return run_tune(config, out, plots, report, resume);
    if (*simulate)
      return run_simulate(params, trace, simulate_report);
    if (*solve)
      return afc::cli::run_solve(equation, problem, std::cout, std::cerr);
    if (*verify)
      return run_verify(verify_params);
    if (*report_command) {
      afc::cli::report_tune_directory(report_dir, report_out, std::cout);
      return afc::cli::kExitOk;
    }
    if (*exporter)
      return run_export(export_params, export_format, export_out, export_name);
    if (*design) {
      if (design_print_defaults) {
        std::cout << (design_scheme == "gp_robust_fnn"
                          ? afc::cli::default_tune_config()
                          : afc::cli::default_scheme_config(design_scheme));
        return afc::cli::kExitOk;
      }
      if (design_config.empty()) {
        std::cerr << "error: design: give a CONFIG file (or --print-defaults)\n";
        return afc::cli::kExitBadInput;
      }
      afc::cli::design_to_directory(design_config, design_out, std::cout);
      return afc::cli::kExitOk;
    }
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
      return afc::cli::run_reproduce(reproduce_config, reproduce_out, reproduce_plots,
                                     reproduce_report, std::cout);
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

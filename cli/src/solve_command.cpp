#include "solve_command.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "afc/design/lyapunov.hpp"
#include "afc/design/riccati.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/io/json_field.hpp"
#include "commands.hpp"

namespace afc::cli {
namespace {

nlohmann::json lyapunov_json(const design::LyapunovResult& r, const char* equation) {
  return {{"equation", equation},
          {"status", "ok"},
          {"method", "bartels-stewart"},
          {"fallback", nullptr},
          {"X", io::to_json_rows(r.x)},
          {"relative_residual", r.relative_residual},
          {"eigenvalue_gap", r.eigenvalue_gap},
          {"spectral_abscissa", r.spectral_abscissa},
          {"separation", r.separation},
          {"refinement_steps", r.refinement_steps}};
}

// "schur", "sign", "doubling" or "qz", with "+newton" when refinement steps were kept.
std::string riccati_method(const design::RiccatiResult& r) {
  std::string name;
  switch (r.method) {
    case design::RiccatiMethod::kHamiltonianSchur:
      name = "schur";
      break;
    case design::RiccatiMethod::kDoubling:
      name = "doubling";
      break;
    case design::RiccatiMethod::kGeneralisedSchur:
      name = "qz";
      break;
    case design::RiccatiMethod::kSignFunction:
      name = "sign";
      break;
  }
  return r.newton_steps > 0 ? name + "+newton" : name;
}

nlohmann::json riccati_json(const design::RiccatiResult& r, const char* equation, bool discrete) {
  nlohmann::json j = {
      {"equation", equation},
      {"status", "ok"},
      {"method", riccati_method(r)},
      {"fallback", r.fallback.empty() ? nlohmann::json() : nlohmann::json(r.fallback)},
      {"X", io::to_json_rows(r.x)},
      {"relative_residual", r.relative_residual},
      {"closed_loop_abscissa", r.closed_loop_abscissa},
      {"separation", r.separation},
      {"newton_steps", r.newton_steps}};
  if (discrete)
    j["doubling_steps"] = r.doubling_steps;
  else if (r.sign_iterations > 0)
    j["sign_iterations"] = r.sign_iterations;
  if (std::isfinite(r.basis_rcond))
    j["basis_rcond"] = r.basis_rcond;
  if (!r.reason.empty())  // a solved problem's reason is a warning (CARE: near-axis spectrum)
    j["warning"] = r.reason;
  return j;
}

// A solver's reason such as "Q must be symmetric" names its matrix first: report it as that field.
[[noreturn]] void fail_on_matrix(const io::JsonField& root, const std::string& reason) {
  if (reason.size() > 2 && reason[1] == ' ' &&
      std::string("ABGQR").find(reason[0]) != std::string::npos && root.has(reason.substr(0, 1))) {
    root.at(reason.substr(0, 1)).fail(reason.substr(2));
  }
  root.fail(reason);
}

}  // namespace

int run_solve(const std::string& kind, const std::string& problem_path, std::ostream& out,
              std::ostream& err) {
  try {
    if (kind != "lyap" && kind != "dlyap" && kind != "care" && kind != "dare") {
      throw io::InputError(problem_path, "",
                           "unknown equation '" + kind + "' (expected lyap, dlyap, care or dare)");
    }
    return solve_text(kind, io::read_file(problem_path), problem_path, out, err);
  } catch (const io::InputError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

int solve_text(const std::string& kind, const std::string& text, const std::string& problem_path,
               std::ostream& out, std::ostream& err) {
  try {
    if (kind != "lyap" && kind != "dlyap" && kind != "care" && kind != "dare") {
      throw io::InputError(problem_path, "",
                           "unknown equation '" + kind + "' (expected lyap, dlyap, care or dare)");
    }
    nlohmann::json tree;
    try {
      tree = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // syntax, and numbers out of range (1e999)
      throw io::InputError(problem_path, "", std::string("not valid JSON: ") + e.what());
    }
    const io::JsonField root(tree, problem_path);
    if (!tree.is_object())
      root.fail("expected a JSON object with the matrices");
    const bool riccati = kind == "care" || kind == "dare";
    if (kind == "care") {
      root.require_only({"A", "B", "Q", "R", "G"});
    } else if (kind == "dare") {
      root.require_only({"A", "B", "Q", "R"});
    } else {
      root.require_only({"A", "Q"});
    }
    const Eigen::MatrixXd a = root.at("A").matrix();
    if (a.rows() != a.cols())
      root.at("A").fail("must be square (got " + std::to_string(a.rows()) + "x" +
                        std::to_string(a.cols()) + ")");
    const auto n = static_cast<std::ptrdiff_t>(a.rows());
    const Eigen::MatrixXd q = root.at("Q").matrix(n, n);

    // The command line reports the separation too: its cost (a few quasi-triangular solves, and
    // for the Riccati equations a Schur form of the closed loop) is nothing beside a process.
    design::LyapunovOptions lyapunov_options;
    lyapunov_options.estimate_separation = true;
    design::RiccatiOptions riccati_options;
    riccati_options.estimate_separation = true;
    nlohmann::json result;
    std::string failure;
    if (!riccati) {
      const design::LyapunovResult r =
          kind == "lyap" ? design::solve_continuous_lyapunov(a, q, lyapunov_options)
                         : design::solve_discrete_lyapunov(a, q, lyapunov_options);
      if (r.status == design::SolveStatus::kInvalidInput)
        fail_on_matrix(root, r.reason);
      if (!r.ok())
        failure = r.reason;
      else
        result = lyapunov_json(r, kind == "lyap" ? "A^T X + X A + Q = 0" : "A^T X A - X + Q = 0");
    } else {
      design::RiccatiResult r;
      const bool with_g = kind == "care" && root.has("G");
      if (with_g) {
        if (root.has("B") || root.has("R"))
          root.at("G").fail("give either G or B and R, not both");
        r = design::solve_care_with_g(a, root.at("G").matrix(n, n), q, riccati_options);
      } else {
        const Eigen::MatrixXd b = root.at("B").matrix(n, -1);
        const Eigen::MatrixXd rr = root.at("R").matrix(b.cols(), b.cols());
        r = kind == "care" ? design::solve_care(a, b, q, rr, riccati_options)
                           : design::solve_dare(a, b, q, rr, riccati_options);
      }
      if (r.status == design::RiccatiStatus::kInvalidInput)
        fail_on_matrix(root, r.reason);
      if (!r.ok())
        failure = r.reason;
      else
        result = riccati_json(r,
                              kind == "care"
                                  ? "A^T X + X A - X G X + Q = 0"
                                  : "A^T X A - X - A^T X B (R + B^T X B)^{-1} B^T X A + Q = 0",
                              kind == "dare");
    }
    if (!failure.empty()) {
      err << "error: " << problem_path << ": no solution: " << failure << "\n";
      return kExitFailure;
    }
    out << result.dump(2) << "\n";
    return kExitOk;
  } catch (const io::InputError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace afc::cli

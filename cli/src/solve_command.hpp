// afc solve lyap|dlyap|care|dare PROBLEM.json: one matrix equation from a JSON file.
#pragma once

#include <ostream>
#include <string>

namespace afc::cli {

/// Reads PROBLEM (a JSON object with matrices among A, B, Q, R, G as arrays of rows), solves the
/// equation named by `kind` and prints one JSON object (X, status, diagnostics) to `out`.
/// Returns the exit code: 0 solved, 1 no solution (the reason on `err`), 2 bad input.
int run_solve(const std::string& kind, const std::string& problem_path, std::ostream& out,
              std::ostream& err);
/// run_solve on the problem's text (`problem_path` names it in messages); the fuzz target's entry.
int solve_text(const std::string& kind, const std::string& text, const std::string& problem_path,
               std::ostream& out, std::ostream& err);

}  // namespace afc::cli

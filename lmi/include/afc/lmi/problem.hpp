// Linear matrix inequalities as they are written in papers: matrix variables, affine matrix
// expressions, definiteness constraints and a linear objective; solved by CSDP and then verified
// independently of the solver.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace afc::lmi {

/// An affine matrix function of the problem's scalar decision variables y:
///   M(y) = M_0 + sum_i y_i M_i  (dense coefficients; the control LMIs are small).
class Expression {
 public:
  Expression() = default;
  /// A constant matrix.
  explicit Expression(const Eigen::MatrixXd& constant) : constant_(constant) {}

  Eigen::Index rows() const { return constant_.rows(); }
  Eigen::Index cols() const { return constant_.cols(); }
  const Eigen::MatrixXd& constant() const { return constant_; }
  const std::map<int, Eigen::MatrixXd>& terms() const { return terms_; }

  /// M(y) at a point.
  Eigen::MatrixXd evaluate(const Eigen::VectorXd& y) const;
  Expression transpose() const;

  Expression& operator+=(const Expression& other);
  Expression& operator-=(const Expression& other);
  friend Expression operator+(Expression a, const Expression& b) { return a += b; }
  friend Expression operator-(Expression a, const Expression& b) { return a -= b; }
  friend Expression operator-(const Expression& a);
  friend Expression operator*(double s, const Expression& a);
  friend Expression operator*(const Eigen::MatrixXd& left, const Expression& a);
  friend Expression operator*(const Expression& a, const Eigen::MatrixXd& right);

  /// [[E11, E12, ...], [E21, ...], ...]: sizes must line up (throws std::invalid_argument).
  static Expression block(const std::vector<std::vector<Expression>>& rows);
  /// The single-variable matrix y_index * coefficient (used by Problem).
  static Expression term(int index, const Eigen::MatrixXd& coefficient);

 private:
  Eigen::MatrixXd constant_;
  std::map<int, Eigen::MatrixXd> terms_;
};

enum class SolveStatus {
  kSolved,              ///< solved, and every constraint verified at the returned point
  kInfeasible,          ///< the LMIs have no solution (CSDP: dual infeasible)
  kUnbounded,           ///< the objective is unbounded below (CSDP: primal infeasible)
  kNumericalTrouble,    ///< the solver stopped short (reduced accuracy, stalls, singular systems)
  kVerificationFailed,  ///< the solver claimed success but a constraint does not hold at its point
};

std::string to_string(SolveStatus status);

struct SolveOptions {
  /// A constraint counts as satisfied when lambda_min(F(y) - margin I) >= -tolerance * max(1,
  /// ||F(y)||_F).
  double verification_tolerance = 1e-7;
  /// CSDP's code 3 ("partial success": tolerances missed by less than a factor 1000) counts as
  /// solved when every constraint then verifies at the returned point. Off by default; the
  /// syntheses whose optimum is degenerate (a minimum gain bound) turn it on, since their result
  /// is rechecked independently anyway.
  bool accept_reduced_accuracy = false;
};

struct Solution {
  SolveStatus status = SolveStatus::kNumericalTrouble;
  std::string reason;
  Eigen::VectorXd y;                    ///< decision variables
  double objective = 0.0;               ///< c^T y at y
  std::vector<double> min_eigenvalues;  ///< of F_k(y) - margin_k I, per constraint, recomputed
  std::vector<Eigen::MatrixXd> duals;   ///< the dual (multiplier) matrix of each constraint
  int solver_code = -1;                 ///< CSDP's return code

  bool ok() const { return status == SolveStatus::kSolved; }
};

/// Decision variables, constraints F_k(y) >= margin_k I and min c^T y.
class Problem {
 public:
  /// An n x n symmetric matrix variable (n (n + 1) / 2 scalars).
  Expression symmetric(int n, const std::string& name);
  /// A rows x cols matrix variable.
  Expression full(int rows, int cols, const std::string& name);
  /// A scalar variable (as a 1 x 1 expression).
  Expression scalar(const std::string& name);

  /// expr >= margin I (semidefinite for margin = 0; give margin > 0 for a strict inequality).
  void require_positive(const Expression& expr, double margin = 0.0, const std::string& name = "");
  /// expr <= -margin I.
  void require_negative(const Expression& expr, double margin = 0.0, const std::string& name = "");
  /// Minimise a 1 x 1 affine expression (feasibility problem when never called).
  void minimize(const Expression& objective);

  int variable_count() const { return static_cast<int>(names_.size()); }
  int constraint_count() const { return static_cast<int>(constraints_.size()); }

  /// Solves with CSDP (silently: afc supplies CSDP's parameters itself, so no param.csdp is read),
  /// then recomputes every constraint at the returned point.
  Solution solve(const SolveOptions& options = {}) const;
  /// The problem in SDPA sparse format (min c^T y s.t. sum y_i F_i - F_0 >= 0), for other solvers.
  std::string to_sdpa() const;

 private:
  struct Constraint {
    Expression expr;  ///< required: expr - margin I >= 0
    double margin;
    std::string name;
  };
  int add_variable(const std::string& name);

  std::vector<std::string> names_;
  std::vector<Constraint> constraints_;
  Expression objective_;
};

}  // namespace afc::lmi

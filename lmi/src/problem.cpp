#include "afc/lmi/problem.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

extern "C" {
#include <csdp/declarations.h>
}

// CSDP's easy_sdp() reads its parameters through initparams(), which looks for a param.csdp file
// in the working directory and otherwise prints an iteration log. afc defines initparams itself
// (the definition in the executable takes precedence over the shared library's), so no stray file
// can change the solver's settings and nothing is printed. These are CSDP's documented defaults.
extern "C" void initparams(struct paramstruc* params, int* pprintlevel) {
  params->axtol = 1.0e-8;
  params->atytol = 1.0e-8;
  params->objtol = 1.0e-8;
  params->pinftol = 1.0e8;
  params->dinftol = 1.0e8;
  params->maxiter = 100;
  params->minstepfrac = 0.90;
  params->maxstepfrac = 0.97;
  params->minstepp = 1.0e-8;
  params->minstepd = 1.0e-8;
  params->usexzgap = 1;
  params->tweakgap = 0;
  params->affine = 0;
  params->perturbobj = 1;
  params->fastmode = 0;
  *pprintlevel = 0;
}

namespace afc::lmi {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved:
      return "solved";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kUnbounded:
      return "unbounded";
    case SolveStatus::kNumericalTrouble:
      return "numerical trouble";
    case SolveStatus::kVerificationFailed:
      return "verification failed";
  }
  return "unknown";
}

int Problem::add_variable(const std::string& name) {
  names_.push_back(name);
  return static_cast<int>(names_.size()) - 1;
}

Expression Problem::symmetric(int n, const std::string& name) {
  if (n < 1)
    throw std::invalid_argument("symmetric variable '" + name + "': size must be >= 1");
  Expression e(Eigen::MatrixXd::Zero(n, n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
      c(i, j) = c(j, i) = 1.0;
      e += Expression::term(
          add_variable(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")"), c);
    }
  }
  return e;
}

Expression Problem::full(int rows, int cols, const std::string& name) {
  if (rows < 1 || cols < 1)
    throw std::invalid_argument("matrix variable '" + name + "': sizes must be >= 1");
  Expression e(Eigen::MatrixXd::Zero(rows, cols));
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      Eigen::MatrixXd c = Eigen::MatrixXd::Zero(rows, cols);
      c(i, j) = 1.0;
      e += Expression::term(
          add_variable(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")"), c);
    }
  }
  return e;
}

Expression Problem::scalar(const std::string& name) {
  return Expression::term(add_variable(name), Eigen::MatrixXd::Ones(1, 1));
}

void Problem::require_positive(const Expression& expr, double margin, const std::string& name) {
  if (expr.rows() != expr.cols() || expr.rows() == 0) {
    throw std::invalid_argument("constraint '" + name + "': the expression must be square (got " +
                                std::to_string(expr.rows()) + "x" + std::to_string(expr.cols()) +
                                ")");
  }
  const auto asymmetric = [](const Eigen::MatrixXd& m) {
    return (m - m.transpose()).norm() > 1e-12 * std::max(1.0, m.norm());
  };
  bool bad = asymmetric(expr.constant());
  for (const auto& term : expr.terms())
    bad = bad || asymmetric(term.second);
  if (bad)
    throw std::invalid_argument("constraint '" + name + "': the expression is not symmetric");
  if (!(margin >= 0.0))
    throw std::invalid_argument("constraint '" + name + "': margin must be >= 0");
  constraints_.push_back({expr, margin, name});
}

void Problem::require_negative(const Expression& expr, double margin, const std::string& name) {
  require_positive(-expr, margin, name);
}

void Problem::minimize(const Expression& objective) {
  if (objective.rows() != 1 || objective.cols() != 1)
    throw std::invalid_argument("objective: must be 1 x 1");
  objective_ = objective;
}

namespace {

double objective_coefficient(const Expression& objective, int index) {
  if (objective.rows() == 0)
    return 0.0;
  auto it = objective.terms().find(index);
  return it == objective.terms().end() ? 0.0 : it->second(0, 0);
}

}  // namespace

Solution Problem::solve(const SolveOptions& options) const {
  Solution out;
  const int m = variable_count(), blocks = constraint_count();
  if (m == 0 || blocks == 0) {
    out.reason = "the problem needs at least one variable and one constraint";
    return out;
  }
  // Every variable must appear in some constraint, or CSDP's Schur complement is singular.
  std::vector<bool> used(static_cast<std::size_t>(m), false);
  for (const auto& c : constraints_)
    for (const auto& term : c.expr.terms())
      if (term.second.norm() > 0.0)
        used[static_cast<std::size_t>(term.first)] = true;
  for (int i = 0; i < m; ++i) {
    if (!used[static_cast<std::size_t>(i)]) {
      out.reason = "variable " + names_[static_cast<std::size_t>(i)] + " appears in no constraint";
      return out;
    }
  }

  // CSDP's form: min a^T y s.t. sum_i y_i A_i - C = Z >= 0. One block per constraint with
  // A_i = F_i and C = -(F_0 - margin I). Arrays are 1-based; CSDP frees them in free_prob().
  int total = 0;
  struct blockmatrix c;
  c.nblocks = blocks;
  c.blocks = static_cast<struct blockrec*>(
      std::malloc(static_cast<std::size_t>(blocks + 1) * sizeof(struct blockrec)));
  for (int b = 0; b < blocks; ++b) {
    const Constraint& k = constraints_[static_cast<std::size_t>(b)];
    const int n = static_cast<int>(k.expr.rows());
    total += n;
    struct blockrec& rec = c.blocks[b + 1];
    rec.blockcategory = MATRIX;
    rec.blocksize = n;
    rec.data.mat =
        static_cast<double*>(std::malloc(static_cast<std::size_t>(n * n) * sizeof(double)));
    const Eigen::MatrixXd f0 = 0.5 * (k.expr.constant() + k.expr.constant().transpose());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        rec.data.mat[j * n + i] = -(f0(i, j) - (i == j ? k.margin : 0.0));
  }
  double* a = static_cast<double*>(std::malloc(static_cast<std::size_t>(m + 1) * sizeof(double)));
  auto* constraints = static_cast<struct constraintmatrix*>(
      std::malloc(static_cast<std::size_t>(m + 1) * sizeof(struct constraintmatrix)));
  for (int i = 0; i < m; ++i) {
    a[i + 1] = objective_coefficient(objective_, i);
    constraints[i + 1].blocks = nullptr;
    // CSDP wants each constraint's blocks in decreasing block order as a linked list.
    for (int b = blocks - 1; b >= 0; --b) {
      const Constraint& k = constraints_[static_cast<std::size_t>(b)];
      auto it = k.expr.terms().find(i);
      if (it == k.expr.terms().end())
        continue;
      const Eigen::MatrixXd fi = 0.5 * (it->second + it->second.transpose());
      const int n = static_cast<int>(fi.rows());
      int count = 0;
      for (int jj = 0; jj < n; ++jj)
        for (int ii = 0; ii <= jj; ++ii)
          count += fi(ii, jj) != 0.0;
      if (count == 0)
        continue;
      auto* block = static_cast<struct sparseblock*>(std::malloc(sizeof(struct sparseblock)));
      block->blocknum = b + 1;
      block->blocksize = n;
      block->constraintnum = i + 1;
      block->nextbyblock = nullptr;
      block->issparse = 1;
      block->numentries = count;
      block->entries =
          static_cast<double*>(std::malloc(static_cast<std::size_t>(count + 1) * sizeof(double)));
      block->iindices =
          static_cast<int*>(std::malloc(static_cast<std::size_t>(count + 1) * sizeof(int)));
      block->jindices =
          static_cast<int*>(std::malloc(static_cast<std::size_t>(count + 1) * sizeof(int)));
      int e = 1;
      for (int jj = 0; jj < n; ++jj) {
        for (int ii = 0; ii <= jj; ++ii) {
          if (fi(ii, jj) == 0.0)
            continue;
          block->entries[e] = fi(ii, jj);
          block->iindices[e] = ii + 1;
          block->jindices[e] = jj + 1;
          ++e;
        }
      }
      block->next = constraints[i + 1].blocks;
      constraints[i + 1].blocks = block;
    }
  }

  struct blockmatrix x, z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  initsoln(total, m, c, a, constraints, &x, &y, &z);
  out.solver_code = easy_sdp(total, m, c, a, constraints, 0.0, &x, &y, &z, &pobj, &dobj);
  out.y.resize(m);
  for (int i = 0; i < m; ++i)
    out.y[i] = y[i + 1];
  for (int b = 0; b < blocks; ++b) {
    const int n = x.blocks[b + 1].blocksize;
    Eigen::MatrixXd dual(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        dual(i, j) = x.blocks[b + 1].data.mat[j * n + i];
    out.duals.push_back(dual);
  }
  free_prob(total, m, c, a, constraints, x, y, z);

  switch (out.solver_code) {
    case 0:
      out.status = SolveStatus::kSolved;
      break;
    case 1:
      out.status = SolveStatus::kUnbounded;
      out.reason = "the objective is unbounded below (CSDP: primal infeasible)";
      return out;
    case 2:
      out.status = SolveStatus::kInfeasible;
      out.reason = "the LMIs are infeasible (CSDP: dual infeasible)";
      return out;
    case 3:
      if (options.accept_reduced_accuracy) {
        out.status = SolveStatus::kSolved;
        out.reason = "reduced accuracy (CSDP code 3), every constraint verified";
        break;
      }
      [[fallthrough]];
    default:
      out.status = SolveStatus::kNumericalTrouble;
      out.reason = "CSDP stopped with code " + std::to_string(out.solver_code) +
                   " (3: reduced accuracy, 4: iteration limit, 5-7: stalled, 8: singular, 9: NaN)";
      break;
  }

  // Independent verification at the returned point.
  out.objective = objective_.rows() ? objective_.evaluate(out.y)(0, 0) : 0.0;
  bool holds = true;
  for (const auto& k : constraints_) {
    Eigen::MatrixXd f = k.expr.evaluate(out.y);
    f = 0.5 * (f + f.transpose());
    const double scale = std::max(1.0, f.norm());
    f.diagonal().array() -= k.margin;
    const double lowest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(f, Eigen::EigenvaluesOnly).eigenvalues()(0);
    out.min_eigenvalues.push_back(lowest);
    if (!(lowest >= -options.verification_tolerance * scale)) {
      holds = false;
      if (out.status == SolveStatus::kSolved) {
        out.reason = "constraint '" + k.name + "' fails at the solver's point (min eigenvalue " +
                     std::to_string(lowest) + ")";
      }
    }
  }
  if (out.status == SolveStatus::kSolved && !holds)
    out.status = SolveStatus::kVerificationFailed;
  return out;
}

std::string Problem::to_sdpa() const {
  std::ostringstream s;
  s.precision(17);
  const int m = variable_count();
  s << "\"afc LMI problem: min c^T y s.t. sum_i y_i F_i - F_0 >= 0\"\n"
    << m << "\n"
    << constraint_count() << "\n";
  for (const auto& k : constraints_)
    s << k.expr.rows() << " ";
  s << "\n";
  for (int i = 0; i < m; ++i)
    s << objective_coefficient(objective_, i) << (i + 1 < m ? " " : "\n");
  auto write = [&](int matrix, int block, const Eigen::MatrixXd& f) {
    for (Eigen::Index j = 0; j < f.cols(); ++j)
      for (Eigen::Index i = 0; i <= j; ++i)
        if (f(i, j) != 0.0)
          s << matrix << " " << block << " " << i + 1 << " " << j + 1 << " " << f(i, j) << "\n";
  };
  for (int b = 0; b < constraint_count(); ++b) {
    const Constraint& k = constraints_[static_cast<std::size_t>(b)];
    Eigen::MatrixXd f0 = -0.5 * (k.expr.constant() + k.expr.constant().transpose());
    f0.diagonal().array() += k.margin;
    write(0, b + 1, f0);
  }
  for (int i = 0; i < m; ++i) {
    for (int b = 0; b < constraint_count(); ++b) {
      auto it = constraints_[static_cast<std::size_t>(b)].expr.terms().find(i);
      if (it != constraints_[static_cast<std::size_t>(b)].expr.terms().end()) {
        write(i + 1, b + 1, 0.5 * (it->second + it->second.transpose()));
      }
    }
  }
  return s.str();
}

}  // namespace afc::lmi

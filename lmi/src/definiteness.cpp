#include "afc/lmi/definiteness.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <sstream>

namespace afc::lmi {

DefinitenessCheck check_positive_definite(const Eigen::MatrixXd& m, double margin) {
  DefinitenessCheck out;
  if (m.rows() != m.cols() || m.rows() == 0) {
    out.reason = "not a non-empty square matrix";
    return out;
  }
  if (!m.allFinite()) {
    out.reason = "has NaN or infinite entries";
    return out;
  }
  out.asymmetry = (m - m.transpose()).norm() / std::max(1.0, m.norm());
  const Eigen::MatrixXd symmetric = 0.5 * (m + m.transpose());
  out.min_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly)
          .eigenvalues()
          .minCoeff();
  if (out.asymmetry > 1e-12) {
    out.reason = "is not symmetric";
  } else if (!(out.min_eigenvalue > margin)) {
    std::ostringstream s;
    s << "smallest eigenvalue " << out.min_eigenvalue << " is not > " << margin;
    out.reason = s.str();
  } else {
    out.holds = true;
  }
  return out;
}

}  // namespace afc::lmi

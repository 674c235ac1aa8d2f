// Independent checks of matrix-inequality certificates: every claimed M > 0 is re-verified here,
// whatever produced it (an SDP solver, a Lyapunov solve, a file).
#pragma once

#include <Eigen/Core>
#include <string>

namespace afc::lmi {

struct DefinitenessCheck {
  double min_eigenvalue = 0.0;  ///< of the symmetric part
  double asymmetry = 0.0;       ///< ||M - M^T||_F / max(1, ||M||_F)
  bool holds = false;           ///< symmetric (to 1e-12) and min_eigenvalue > margin
  std::string reason;           ///< why it does not hold
};

/// Checks M > margin * I (strict) for a square matrix; non-finite or non-square input fails.
DefinitenessCheck check_positive_definite(const Eigen::MatrixXd& m, double margin = 0.0);

}  // namespace afc::lmi

// Random test matrices shared by the solver and LMI tests (reproducible from a seed).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <random>

namespace afc::test {

/// Entries i.i.d. N(0, scale^2).
inline Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng,
                                     double scale = 1.0) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      m(i, j) = scale * normal(rng);
  return m;
}

/// A random n x n matrix shifted so that its spectral abscissa is -margin (Hurwitz, non-normal,
/// with complex eigenvalues in general).
inline Eigen::MatrixXd random_hurwitz(Eigen::Index n, std::mt19937& rng, double margin,
                                      double scale = 1.0) {
  Eigen::MatrixXd a = random_matrix(n, n, rng, scale);
  const double abscissa =
      Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().maxCoeff();
  a -= (abscissa + margin) * Eigen::MatrixXd::Identity(n, n);
  return a;
}

}  // namespace afc::test

#include <stdexcept>
#include <string>

#include "afc/lmi/problem.hpp"

namespace afc::lmi {

Eigen::MatrixXd Expression::evaluate(const Eigen::VectorXd& y) const {
  Eigen::MatrixXd m = constant_;
  for (const auto& [index, coefficient] : terms_)
    m += y[index] * coefficient;
  return m;
}

Expression Expression::transpose() const {
  Expression t(constant_.transpose());
  for (const auto& [index, coefficient] : terms_)
    t.terms_[index] = coefficient.transpose();
  return t;
}

namespace {
void require_same_size(const Expression& a, const Expression& b, const char* op) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    throw std::invalid_argument(std::string("LMI expression ") + op + ": sizes " +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()) +
                                " and " + std::to_string(b.rows()) + "x" +
                                std::to_string(b.cols()) + " differ");
  }
}
}  // namespace

Expression& Expression::operator+=(const Expression& other) {
  require_same_size(*this, other, "+");
  constant_ += other.constant_;
  for (const auto& [index, coefficient] : other.terms_) {
    auto it = terms_.find(index);
    if (it == terms_.end()) {
      terms_[index] = coefficient;
    } else {
      it->second += coefficient;
    }
  }
  return *this;
}

Expression& Expression::operator-=(const Expression& other) {
  return *this += -other;
}

Expression operator-(const Expression& a) {
  return -1.0 * a;
}

Expression operator*(double s, const Expression& a) {
  Expression out(s * a.constant_);
  for (const auto& [index, coefficient] : a.terms_)
    out.terms_[index] = s * coefficient;
  return out;
}

Expression operator*(const Eigen::MatrixXd& left, const Expression& a) {
  if (left.cols() != a.rows())
    throw std::invalid_argument("LMI expression: matrix * expression sizes do not match");
  Expression out(left * a.constant_);
  for (const auto& [index, coefficient] : a.terms_)
    out.terms_[index] = left * coefficient;
  return out;
}

Expression operator*(const Expression& a, const Eigen::MatrixXd& right) {
  if (a.cols() != right.rows())
    throw std::invalid_argument("LMI expression: expression * matrix sizes do not match");
  Expression out(a.constant_ * right);
  for (const auto& [index, coefficient] : a.terms_)
    out.terms_[index] = coefficient * right;
  return out;
}

Expression Expression::term(int index, const Eigen::MatrixXd& coefficient) {
  Expression e(Eigen::MatrixXd::Zero(coefficient.rows(), coefficient.cols()));
  e.terms_[index] = coefficient;
  return e;
}

Expression Expression::block(const std::vector<std::vector<Expression>>& rows) {
  if (rows.empty() || rows[0].empty())
    throw std::invalid_argument("LMI block matrix: empty");
  std::vector<Eigen::Index> heights, widths;
  for (const auto& row : rows) {
    if (row.size() != rows[0].size())
      throw std::invalid_argument("LMI block matrix: rows of different lengths");
    heights.push_back(row[0].rows());
  }
  for (const auto& e : rows[0])
    widths.push_back(e.cols());
  Eigen::Index total_rows = 0, total_cols = 0;
  for (auto h : heights)
    total_rows += h;
  for (auto w : widths)
    total_cols += w;
  Expression out(Eigen::MatrixXd::Zero(total_rows, total_cols));
  Eigen::Index r0 = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Eigen::Index c0 = 0;
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      const Expression& e = rows[i][j];
      if (e.rows() != heights[i] || e.cols() != widths[j]) {
        throw std::invalid_argument("LMI block matrix: block (" + std::to_string(i) + ", " +
                                    std::to_string(j) +
                                    ") does not fit its row height or column width");
      }
      out.constant_.block(r0, c0, e.rows(), e.cols()) = e.constant_;
      for (const auto& [index, coefficient] : e.terms_) {
        auto it = out.terms_.find(index);
        if (it == out.terms_.end())
          it = out.terms_.emplace(index, Eigen::MatrixXd::Zero(total_rows, total_cols)).first;
        it->second.block(r0, c0, e.rows(), e.cols()) = coefficient;
      }
      c0 += widths[j];
    }
    r0 += heights[i];
  }
  return out;
}

}  // namespace afc::lmi

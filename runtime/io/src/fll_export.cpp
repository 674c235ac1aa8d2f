#include "afc/io/fll_export.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace afc::io {
namespace {

std::string exact(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_'))
    return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  }
  return true;
}

struct Output {
  std::string name;
  Eigen::VectorXd consequents;  ///< one per rule
};

// fuzzylite's Gaussian is exp(-(x - c)^2 / (2 s^2)); afc's unit-exponent form exp(-((x - c)/w)^2)
// is the same set with s = w / sqrt(2).
double fuzzylite_width(double width, runtime::GaussianForm form) {
  return form == runtime::GaussianForm::kUnitExponent ? width / std::sqrt(2.0) : width;
}

std::string engine_text(const std::string& name, const std::string& description,
                        const std::vector<std::string>& input_names,
                        const std::vector<runtime::InputPartition>& partitions,
                        runtime::GaussianForm form, const std::vector<Output>& outputs) {
  std::ostringstream out;
  out << "Engine: " << name << "\n";
  out << "  description: " << description << "\n";
  for (std::size_t j = 0; j < partitions.size(); ++j) {
    const runtime::InputPartition& p = partitions[j];
    if (p.shoulders) {
      throw std::invalid_argument("input " + input_names[j] +
                                  " has shouldered sets, which FLL's Gaussian cannot express");
    }
    out << "InputVariable: " << input_names[j] << "\n"
        << "  enabled: true\n  range: -inf inf\n  lock-range: false\n";
    for (std::size_t k = 0; k < p.centres.size(); ++k) {
      out << "  term: s" << k << " Gaussian " << exact(p.centres[k]) << " "
          << exact(fuzzylite_width(p.widths[k], form)) << "\n";
    }
  }
  for (const Output& o : outputs) {
    out << "OutputVariable: " << o.name << "\n"
        << "  enabled: true\n  range: -inf inf\n  lock-range: false\n  aggregation: none\n"
        << "  defuzzifier: WeightedAverage TakagiSugeno\n  default: nan\n"
        << "  lock-previous: false\n";
    for (Eigen::Index i = 0; i < o.consequents.size(); ++i)
      out << "  term: r" << i << " Constant " << exact(o.consequents[i]) << "\n";
  }
  out << "RuleBlock: rules\n  enabled: true\n  conjunction: AlgebraicProduct\n"
      << "  disjunction: none\n  implication: none\n  activation: General\n";
  // Rule i has grid index (i_1, ..., i_N), the first input varying slowest (GridBasis).
  std::size_t rules = 1;
  for (const auto& p : partitions)
    rules *= p.centres.size();
  std::vector<std::size_t> index(partitions.size(), 0);
  for (std::size_t i = 0; i < rules; ++i) {
    out << "  rule: if ";
    for (std::size_t j = 0; j < partitions.size(); ++j)
      out << (j ? " and " : "") << input_names[j] << " is s" << index[j];
    out << " then ";
    for (std::size_t k = 0; k < outputs.size(); ++k)
      out << (k ? " and " : "") << outputs[k].name << " is r" << i;
    out << "\n";
    for (std::size_t j = partitions.size(); j-- > 0;) {
      if (++index[j] < partitions[j].centres.size())
        break;
      index[j] = 0;
    }
  }
  return out.str();
}

}  // namespace

std::string export_fll(const FrozenFile& file, const std::string& name) {
  if (!is_identifier(name))
    throw std::invalid_argument("the engine name '" + name + "' is not an identifier");
  if (const auto* gp = std::get_if<runtime::GpRobustFnnParams>(&file.controller)) {
    std::vector<std::string> inputs;
    for (int i = 0; i < gp->order; ++i)
      inputs.push_back("x" + std::to_string(i + 1));
    inputs.push_back("u");
    std::vector<Output> outputs;
    for (Eigen::Index k = 0; k < gp->initial_consequents.cols(); ++k)
      outputs.push_back({"theta" + std::to_string(k), gp->initial_consequents.col(k)});
    return engine_text(name,
                       "afc gp_robust_fnn rule base: theta_k(x, u) = sum_i w_i theta_ik (frozen "
                       "initial consequents)",
                       inputs, gp->partitions, gp->membership_form, outputs);
  }
  if (const auto* mimo = std::get_if<runtime::MimoRegularisedFuzzyParams>(&file.controller)) {
    std::vector<std::string> inputs;
    for (std::size_t j = 0; j < mimo->partitions.size(); ++j)
      inputs.push_back("x" + std::to_string(j + 1));
    std::vector<Output> outputs;
    const int p = mimo->outputs;
    for (int i = 0; i < p; ++i)
      outputs.push_back({"f" + std::to_string(i + 1), mimo->theta_f0.col(i)});
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < p; ++j) {
        outputs.push_back(
            {"g" + std::to_string(i + 1) + std::to_string(j + 1), mimo->theta_g0.col(i * p + j)});
      }
    }
    return engine_text(name,
                       "afc mimo_regularised_fuzzy rule base: F_hat_i and G_hat_ij (frozen initial "
                       "consequents)",
                       inputs, mimo->partitions, mimo->membership_form, outputs);
  }
  throw std::invalid_argument("scheme '" + file.scheme +
                              "' has no full-grid type-1 Takagi-Sugeno rule base that FLL can "
                              "express (supported: gp_robust_fnn, mimo_regularised_fuzzy)");
}

}  // namespace afc::io

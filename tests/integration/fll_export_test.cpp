// afc export --format fll: fuzzylite loads the engine and its outputs equal afc's own rule base
// (sum_i w_i theta_ik from the runtime GridBasis) to 1e-9 at random inputs, inside and outside the
// sets' span.
#include "afc/io/fll_export.hpp"

#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace {

// Loads `fll` with fuzzylite and compares every output with the afc rule base on `samples` random
// points drawn from [low, high] per input.
void expect_fuzzylite_matches(const std::string& fll,
                              const std::vector<afc::runtime::InputPartition>& partitions,
                              afc::runtime::GaussianForm form, const Eigen::MatrixXd& consequents,
                              const std::vector<std::string>& output_names, double low,
                              double high) {
  // fuzzylite skips a rule whose activation is below its machine epsilon (1e-6 by default), which
  // changes a T-S output by up to ~1e-5 where some rules fire weakly (measured 4e-5 on seed 000's
  // grid); the exact sum needs the threshold at 0 (a fuzzylite setting, not part of the FLL text).
  struct ThresholdOff {
    double saved = fl::fuzzylite::macheps();
    ThresholdOff() { fl::fuzzylite::setMachEps(0.0); }
    ~ThresholdOff() { fl::fuzzylite::setMachEps(saved); }
  } threshold_off;
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll));
  std::string why;
  ASSERT_TRUE(engine->isReady(&why)) << why;
  ASSERT_EQ(engine->numberOfInputVariables(), partitions.size());
  ASSERT_EQ(engine->numberOfOutputVariables(), output_names.size());
  afc::runtime::GridBasis<double> basis(partitions, form);
  Eigen::VectorXd z(static_cast<Eigen::Index>(partitions.size()));
  Eigen::VectorXd w(consequents.rows());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> draw(low, high);
  double worst = 0.0;
  for (int sample = 0; sample < 200; ++sample) {
    for (Eigen::Index j = 0; j < z.size(); ++j) {
      z[j] = draw(rng);
      engine->getInputVariable(static_cast<std::size_t>(j))->setValue(z[j]);
    }
    engine->process();
    basis.evaluate(z.data(), w.data());
    for (std::size_t k = 0; k < output_names.size(); ++k) {
      const double afc_value = w.dot(consequents.col(static_cast<Eigen::Index>(k)));
      const double fl_value = engine->getOutputVariable(output_names[k])->getValue();
      const double error = std::abs(fl_value - afc_value) / std::max(1.0, std::abs(afc_value));
      worst = std::max(worst, error);
      ASSERT_LE(error, 1e-9) << output_names[k] << " at sample " << sample;
    }
  }
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(FllExport, SeedZeroRuleBaseMatchesFuzzylite) {
  afc::io::FrozenFile file;
  file.scheme = "gp_robust_fnn";
  const afc::runtime::GpRobustFnnParams p = afc::examples::seed000_smooth_params();
  file.controller = p;
  const std::string fll = afc::io::export_fll(file, "seed000");
  std::vector<std::string> names;
  for (Eigen::Index k = 0; k < p.initial_consequents.cols(); ++k)
    names.push_back("theta" + std::to_string(k));
  expect_fuzzylite_matches(fll, p.partitions, p.membership_form, p.initial_consequents, names, -1.5,
                           1.5);
}

TEST(FllExport, SeedFourRuleBaseMatchesFuzzylite) {
  afc::io::FrozenFile file;
  file.scheme = "mimo_regularised_fuzzy";
  const afc::runtime::MimoRegularisedFuzzyParams p = afc::examples::seed004_params(150.0);
  file.controller = p;
  const std::string fll = afc::io::export_fll(file, "seed004");
  Eigen::MatrixXd consequents(p.theta_f0.rows(), p.theta_f0.cols() + p.theta_g0.cols());
  consequents << p.theta_f0, p.theta_g0;
  std::vector<std::string> names = {"f1", "f2", "g11", "g12", "g21", "g22"};
  expect_fuzzylite_matches(fll, p.partitions, p.membership_form, consequents, names, -2.0, 2.0);
}

TEST(FllExport, SchemesWithoutATypeOneGridAreRefusedWithTheReason) {
  afc::io::FrozenFile file;
  file.scheme = "hinf_tracking";
  file.controller = afc::examples::seed003_params(0.5, 1e-3);
  try {
    afc::io::export_fll(file, "x");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hinf_tracking"), std::string::npos) << e.what();
  }
  file.scheme = "gp_robust_fnn";
  file.controller = afc::examples::seed000_smooth_params();
  EXPECT_THROW(afc::io::export_fll(file, "not an identifier"), std::invalid_argument);
}

}  // namespace

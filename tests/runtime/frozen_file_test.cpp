#include "afc/io/frozen_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/io/input_error.hpp"
#include "afc/io/sha256.hpp"

namespace afc::io {
namespace {

FrozenFile designed_file() {
  design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  spec.grids = {{-0.5, 0.5, 3, 0.0}, {-0.5, 0.5, 3, 0.0}, {-50, 50, 2, 0.0}};
  const design::GpRobustFnnDesign d = design::design_gp_robust_fnn(spec);
  FrozenFile f;
  f.controller = d.params;
  f.certificate = d.certificate;
  f.provenance = {{"note", "test"}};
  f.scenario = {{"anything", 1}};
  return f;
}

// Re-seals an edited JSON document with a fresh checksum, to reach the checks after it.
std::string reseal(nlohmann::json j) {
  j.erase("checksum");
  j["checksum"] = "sha256:" + sha256_hex(canonical_text(j));
  return j.dump(2);
}

std::string error_of(const std::string& text) {
  try {
    parse(text, "f.afc.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FrozenFile, RoundTripIsBitExact) {
  const FrozenFile f = designed_file();
  const FrozenFile back = parse(serialise(f), "mem");
  const runtime::GpRobustFnnParams& a = parameters<runtime::GpRobustFnnParams>(f);
  const runtime::GpRobustFnnParams& b = parameters<runtime::GpRobustFnnParams>(back);
  EXPECT_EQ(a.lyapunov_p, b.lyapunov_p);
  EXPECT_EQ(a.lyapunov_q, b.lyapunov_q);
  EXPECT_EQ(a.kappa, b.kappa);
  EXPECT_EQ(a.initial_consequents, b.initial_consequents);
  EXPECT_EQ(a.radii, b.radii);
  ASSERT_EQ(a.partitions.size(), b.partitions.size());
  for (std::size_t j = 0; j < a.partitions.size(); ++j) {
    EXPECT_EQ(a.partitions[j].centres, b.partitions[j].centres);
    EXPECT_EQ(a.partitions[j].widths, b.partitions[j].widths);
  }
  EXPECT_EQ(a.sample_time, b.sample_time);
  EXPECT_EQ(a.learning_rate, b.learning_rate);
  EXPECT_EQ(serialise(back), serialise(f));
  EXPECT_EQ(back.provenance, f.provenance);
}

TEST(FrozenFile, LayoutDoesNotMatterButEveryValueDoes) {
  const nlohmann::json j = to_json(designed_file());
  EXPECT_NO_THROW(parse(j.dump(), "compact"));
  EXPECT_NO_THROW(parse(j.dump(7), "wide"));

  std::string text = serialise(designed_file());
  const std::size_t at = text.find("\"learning_rate\": 10");
  ASSERT_NE(at, std::string::npos);
  text[at + std::string("\"learning_rate\": 1").size()] = '1';  // 10 -> 11
  const std::string message = error_of(text);
  EXPECT_NE(message.find("f.afc.json: checksum: mismatch"), std::string::npos) << message;
}

TEST(FrozenFile, StrictChecksAfterTheChecksum) {
  const nlohmann::json good = to_json(designed_file());
  auto edited = [&](auto&& change) {
    nlohmann::json j = good;
    change(j);
    return error_of(reseal(j));
  };
  EXPECT_NE(edited([](auto& j) { j["version"] = 2; }).find("version: version 2 is not supported"),
            std::string::npos);
  EXPECT_NE(
      edited([](auto& j) { j["controller"]["extra"] = 1; }).find("controller.extra: unknown key"),
      std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["adaptation"].erase("zeta");
            }).find("controller.adaptation.zeta: missing"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["adaptation"]["zeta"] = 2.5;
            }).find("controller.adaptation.zeta: must lie in [1, 2]"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["P"][0][0] = 16.0;
            }).find("controller.P: does not solve"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["P"] = {{1.0, 2.0}, {2.0, 1.0}};
            }).find("controller.P: is not positive definite"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["memberships"]["inputs"][0]["widths"][1] = -1.0;
            }).find("controller.memberships.inputs[0].widths[1]: must be > 0"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["controller"]["kappa"] = {1.0};
            }).find("controller.kappa: expected 2 numbers, got 1"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) { j["scheme"] = "nope"; }).find("scheme: unknown scheme 'nope'"),
            std::string::npos);
  EXPECT_NE(edited([](auto& j) {
              j["sample_time"] = "fast";
            }).find("sample_time: expected a number, got a string"),
            std::string::npos);
  EXPECT_NE(error_of("{\"format\": ").find("f.afc.json: not valid JSON"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// The other schemes: mimo_regularised_fuzzy (004), observer_it2_fnn (001), hybrid_petri_fnn (002)
// and hinf_tracking (003).

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Size and every entry (Eigen's == needs equal sizes).
bool same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}
#define EXPECT_SAME(a, b) EXPECT_TRUE(same((a), (b))) << #a << "\n" << (a) << "\nvs\n" << (b)

void expect_equal(const std::vector<runtime::InputPartition>& a,
                  const std::vector<runtime::InputPartition>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_EQ(a[j].centres, b[j].centres) << "input " << j;
    EXPECT_EQ(a[j].widths, b[j].widths) << "input " << j;
    EXPECT_EQ(a[j].shoulders, b[j].shoulders) << "input " << j;
  }
}

void expect_equal(const std::vector<runtime::PairPartition>& a,
                  const std::vector<runtime::PairPartition>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_EQ(a[j].centre_p, b[j].centre_p) << "set " << j;
    EXPECT_EQ(a[j].centre_q, b[j].centre_q) << "set " << j;
    EXPECT_EQ(a[j].narrow, b[j].narrow) << "set " << j;
    EXPECT_EQ(a[j].wide, b[j].wide) << "set " << j;
  }
}

void expect_equal(const runtime::MimoRegularisedFuzzyParams& a,
                  const runtime::MimoRegularisedFuzzyParams& b) {
  EXPECT_EQ(a.outputs, b.outputs);
  EXPECT_EQ(a.sample_time, b.sample_time);
  expect_equal(a.partitions, b.partitions);
  EXPECT_EQ(a.membership_form, b.membership_form);
  EXPECT_SAME(a.lambda, b.lambda);
  EXPECT_SAME(a.k0, b.k0);
  EXPECT_SAME(a.theta_f0, b.theta_f0);
  EXPECT_SAME(a.theta_g0, b.theta_g0);
  EXPECT_EQ(a.eta_f, b.eta_f);
  EXPECT_EQ(a.eta_g, b.eta_g);
  EXPECT_EQ(a.eta_0, b.eta_0);
  EXPECT_EQ(a.delta0, b.delta0);
  EXPECT_EQ(a.eps0, b.eps0);
  EXPECT_SAME(a.epsbar_f, b.epsbar_f);
  EXPECT_SAME(a.epsbar_g, b.epsbar_g);
  EXPECT_EQ(a.input_bound, b.input_bound);
  EXPECT_EQ(a.guard, b.guard);
}

void expect_equal(const runtime::ObserverIt2FnnParams& a, const runtime::ObserverIt2FnnParams& b) {
  EXPECT_EQ(a.subsystems, b.subsystems);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.sample_time, b.sample_time);
  EXPECT_SAME(a.kc, b.kc);
  EXPECT_SAME(a.ko, b.ko);
  EXPECT_SAME(a.pc, b.pc);
  EXPECT_SAME(a.po, b.po);
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    const auto &x = a.channels[i], &y = b.channels[i];
    expect_equal(x.f_sets, y.f_sets);
    expect_equal(x.g_sets, y.g_sets);
    EXPECT_EQ(x.f_inputs, y.f_inputs);
    EXPECT_EQ(x.g_inputs, y.g_inputs);
    EXPECT_SAME(x.theta_f0, y.theta_f0);
    EXPECT_SAME(x.theta_g0, y.theta_g0);
    EXPECT_EQ(x.known_g, y.known_g);
  }
  EXPECT_EQ(a.gamma_f, b.gamma_f);
  EXPECT_EQ(a.gamma_g, b.gamma_g);
  EXPECT_EQ(a.gamma_ef, b.gamma_ef);
  EXPECT_EQ(a.gamma_eg, b.gamma_eg);
  EXPECT_EQ(a.gamma_d, b.gamma_d);
  EXPECT_EQ(a.eps, b.eps);
  EXPECT_EQ(a.bound_cap, b.bound_cap);
  EXPECT_EQ(a.weight_f_limit, b.weight_f_limit);
  EXPECT_EQ(a.weight_g_min, b.weight_g_min);
  EXPECT_EQ(a.weight_g_max, b.weight_g_max);
  EXPECT_EQ(a.compensator, b.compensator);
  EXPECT_EQ(a.smoothing, b.smoothing);
  EXPECT_EQ(a.error_signal, b.error_signal);
  EXPECT_EQ(a.output_limit, b.output_limit);
}

void expect_equal(const runtime::HybridPetriFnnParams& a, const runtime::HybridPetriFnnParams& b) {
  EXPECT_EQ(a.outputs, b.outputs);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.sample_time, b.sample_time);
  expect_equal(a.partitions, b.partitions);
  EXPECT_EQ(a.membership_form, b.membership_form);
  EXPECT_EQ(a.normalisation, b.normalisation);
  EXPECT_EQ(a.k_a, b.k_a);
  EXPECT_EQ(a.k_b, b.k_b);
  EXPECT_SAME(a.kc, b.kc);
  EXPECT_SAME(a.ko, b.ko);
  EXPECT_SAME(a.initial_estimate, b.initial_estimate);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.gamma_f, b.gamma_f);
  EXPECT_EQ(a.gamma_g, b.gamma_g);
  EXPECT_EQ(a.gamma_d, b.gamma_d);
  for (const auto& [x, y] : {std::pair{a.band_f, b.band_f}, std::pair{a.band_g, b.band_g},
                             std::pair{a.band_d, b.band_d}}) {
    EXPECT_EQ(x.radius, y.radius);
    EXPECT_EQ(x.zeta, y.zeta);
  }
  EXPECT_EQ(a.projection, b.projection);
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.eps_g, b.eps_g);
  EXPECT_SAME(a.rho, b.rho);
  EXPECT_SAME(a.varpi, b.varpi);
  EXPECT_SAME(a.theta_f0, b.theta_f0);
  EXPECT_SAME(a.theta_g0, b.theta_g0);
  EXPECT_SAME(a.theta_d0, b.theta_d0);
  EXPECT_EQ(a.output_limit, b.output_limit);
}

// Steps the facade and a directly built scheme side by side over 1000 samples of smooth,
// non-trivial signals, expecting bit-identical outputs and faults, then once more after reset().
// Returns the largest |u| (to show the signals were not trivial).
template <typename Direct>
double expect_bit_identical(runtime::Controller& facade, Direct& direct) {
  const runtime::ControllerShape shape = facade.shape();
  std::vector<double> x(static_cast<std::size_t>(shape.states)),
      r(static_cast<std::size_t>(shape.references)), u(static_cast<std::size_t>(shape.inputs)),
      v(static_cast<std::size_t>(shape.inputs));
  double largest = 0.0;
  int mismatches = 0;
  for (int k = 0; k < 1001 && mismatches == 0; ++k) {
    if (k == 1000) {
      facade.reset();
      direct.reset();
    }
    for (std::size_t j = 0; j < x.size(); ++j)
      x[j] = 0.3 * std::sin(0.013 * k * static_cast<double>(j + 1) + 0.5 * static_cast<double>(j));
    for (std::size_t j = 0; j < r.size(); ++j)
      r[j] = 0.2 * std::cos(0.011 * k * static_cast<double>(j + 2) + static_cast<double>(j));
    facade.step(x.data(), r.data(), u.data());
    direct.step(x.data(), r.data(), v.data());
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (u[i] != v[i] || !std::isfinite(u[i]))
        ++mismatches;
      EXPECT_EQ(u[i], v[i]) << "step " << k << ", input " << i;
      largest = std::max(largest, std::abs(u[i]));
    }
    EXPECT_EQ(facade.faults(), direct.faults()) << "step " << k;
  }
  return largest;
}

// Edits the JSON of `file`, re-seals it and expects "f.afc.json: FIELD: reason..." (`expected`
// holds the field and the start of the reason).
void expect_error(const FrozenFile& file, const std::function<void(nlohmann::json&)>& change,
                  const std::string& expected) {
  nlohmann::json j = to_json(file);
  change(j);
  const std::string message = error_of(reseal(j));
  EXPECT_NE(message.find("f.afc.json: " + expected), std::string::npos)
      << "expected: " << expected << "\n     got: " << message;
}

// An edit without re-sealing is caught by the checksum first, whatever it hit.
void expect_checksum_mismatch(const FrozenFile& file,
                              const std::function<void(nlohmann::json&)>& change) {
  nlohmann::json j = to_json(file);
  change(j);
  const std::string message = error_of(j.dump(2));
  EXPECT_NE(message.find("f.afc.json: checksum: mismatch"), std::string::npos) << message;
}

FrozenFile seed004_file(double input_bound) {
  FrozenFile f = freeze(examples::seed004_params(input_bound));
  f.provenance = {{"note", "seed 004"}};
  return f;
}

FrozenFile seed001_file() {
  FrozenFile f = freeze(examples::seed001_example2_params(), Eigen::Matrix2d::Identity(),
                        Eigen::Matrix2d::Identity());
  f.provenance = {{"note", "seed 001"}};
  return f;
}

FrozenFile seed002_file() {
  FrozenFile f = freeze(examples::seed002_case1_params(0.3));
  f.provenance = {{"note", "seed 002"}};
  return f;
}

TEST(FrozenFileMimoRegularisedFuzzy, RoundTripAndRegistryAreBitExact) {
  // Seed 004 with a tanh input bound, and without one but with saturating outer sets on q_1.
  runtime::MimoRegularisedFuzzyParams unbounded =
      examples::seed004_params(std::numeric_limits<double>::infinity());
  unbounded.partitions[0].shoulders = true;
  for (const FrozenFile& f : {seed004_file(150.0), freeze(unbounded)}) {
    EXPECT_EQ(f.scheme, "mimo_regularised_fuzzy");
    const std::string text = serialise(f);
    const FrozenFile back = parse(text, "mem");
    ASSERT_EQ(back.scheme, "mimo_regularised_fuzzy");
    const auto& a = parameters<runtime::MimoRegularisedFuzzyParams>(f);
    const auto& b = parameters<runtime::MimoRegularisedFuzzyParams>(back);
    expect_equal(a, b);
    EXPECT_EQ(a.partitions[0].shoulders, b.partitions[0].shoulders);
    EXPECT_EQ(serialise(back), text);
    EXPECT_EQ(back.provenance, f.provenance);
    const auto& certificate = std::get<MimoRegularisedFuzzyCertificate>(back.certificate);
    EXPECT_EQ(certificate.lambda_min, 25.0);
    EXPECT_EQ(certificate.k0_min, 15.0);
    EXPECT_EQ(to_json(back)["dimensions"]["rules"], 81);

    runtime::Controller facade = make_controller(back);
    EXPECT_EQ(facade.scheme(), "mimo_regularised_fuzzy");
    EXPECT_EQ(facade.shape().states, 4);
    EXPECT_EQ(facade.shape().references, 6);
    EXPECT_EQ(facade.shape().inputs, 2);
    runtime::MimoRegularisedFuzzyController<double> direct(a);
    EXPECT_GT(expect_bit_identical(facade, direct), 1.0);
  }
}

TEST(FrozenFileMimoRegularisedFuzzy, StrictChecks) {
  const FrozenFile f = seed004_file(150.0);
  expect_error(
      f, [](auto& j) { j["controller"]["etta_f"] = 0.5; }, "controller.etta_f: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"].erase("eps0"); }, "controller.eps0: missing");
  expect_error(
      f, [](auto& j) { j["certificate"].erase("k0_min"); }, "certificate.k0_min: missing");
  expect_error(
      f, [](auto& j) { j["controller"]["lambda"] = {25.0}; },
      "controller.lambda: expected 2 numbers, got 1");
  expect_error(
      f, [](auto& j) { j["controller"]["theta_g0"].erase(80); },
      "controller.theta_g0: expected 81 rows, got 80");
  expect_error(
      f, [](auto& j) { j["controller"]["epsbar_g"][1] = {0.2}; },
      "controller.epsbar_g[1]: expected 2 columns like row 0");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["inputs"].erase(3); },
      "controller.memberships.inputs: expected 2 p (one per state q_i, q_i') = 4 inputs, got 3");
  expect_error(
      f, [](auto& j) { j["dimensions"]["rules"] = 80; },
      "dimensions.rules: does not match the product of the fuzzy-set counts");
  expect_error(
      f, [](auto& j) { j["dimensions"]["outputs"] = 9; }, "dimensions.outputs: must lie in [1, 8]");
  expect_error(
      f, [](auto& j) { j["controller"]["eps0"] = kNaN; },
      "controller.eps0: missing: the value is null (JSON cannot hold NaN");
  expect_error(
      f, [](auto& j) { j["controller"]["lambda"][1] = kNaN; },
      "controller.lambda[1]: expected a finite number, got null (JSON cannot hold NaN");
  expect_error(
      f, [](auto& j) { j["controller"]["input_bound"] = kNaN; },
      "controller.input_bound: missing: the value is null");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["inputs"][2]["widths"][1] = 0.0; },
      "controller.memberships.inputs[2].widths[1]: must be > 0");
  expect_error(
      f, [](auto& j) { j["controller"]["lambda"][0] = -25.0; },
      "controller.lambda[0]: must be > 0, got -25 (s = e' + lambda e must be stable)");
  expect_error(
      f, [](auto& j) { j["controller"]["k0"][1] = 0.0; }, "controller.k0[1]: must be > 0, got 0");
  expect_error(
      f, [](auto& j) { j["controller"]["epsbar_f"][0] = -0.1; },
      "controller.epsbar_f[0]: must be >= 0, got -0.1");
  expect_error(
      f, [](auto& j) { j["controller"]["guard"] = 0.0; }, "controller.guard: must be > 0, got 0");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["form"] = "triangle"; },
      "controller.memberships.form: 'triangle' is not one of: unit_exponent, half_exponent");
  expect_error(
      f, [](auto& j) { j["certificate"]["k0_min"] = 10.0; },
      "certificate.k0_min: states 10 but the stored parameters give 15");
  expect_checksum_mismatch(f, [](auto& j) { j["controller"]["eps0"] = 0.002; });

  // A NaN in the parameters is written as null, so the file would not load back: refused.
  runtime::MimoRegularisedFuzzyParams bad = examples::seed004_params(150.0);
  bad.eta_g = kNaN;
  const std::string message = error_of(serialise(freeze(bad)));
  EXPECT_NE(message.find("controller.eta_g: missing: the value is null"), std::string::npos)
      << message;
}

TEST(FrozenFileObserverIt2Fnn, RoundTripAndRegistryAreBitExact) {
  // Seed 001 Ex. 2 as stored (its f networks mix 2-D sets and a one-input set), and a variant with
  // known g in the first subsystem, an output limit and the output-only error signal.
  runtime::ObserverIt2FnnParams variant = examples::seed001_example2_params();
  variant.channels[0].g_sets.clear();
  variant.channels[0].g_inputs.clear();
  variant.channels[0].theta_g0.resize(0);
  variant.channels[0].known_g = 0.8;
  variant.output_limit = 40.0;
  variant.error_signal = runtime::ObservationErrorSignal::kOutputOnly;
  variant.compensator = runtime::CompensatorForm::kExact;
  variant.smoothing = 1.0;
  FrozenFile second = freeze(variant, Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity());
  for (const FrozenFile& f : {seed001_file(), second}) {
    EXPECT_EQ(f.scheme, "observer_it2_fnn");
    const std::string text = serialise(f);
    const FrozenFile back = parse(text, "mem");
    const auto& a = parameters<runtime::ObserverIt2FnnParams>(f);
    const auto& b = parameters<runtime::ObserverIt2FnnParams>(back);
    expect_equal(a, b);
    EXPECT_EQ(serialise(back), text);
    const auto& certificate = std::get<ObserverIt2FnnCertificate>(back.certificate);
    EXPECT_SAME(certificate.qc, Eigen::MatrixXd(Eigen::Matrix2d::Identity()));
    EXPECT_LT(certificate.pc_relative_residual, 1e-14);
    EXPECT_LT(certificate.po_relative_residual, 1e-14);
    EXPECT_GT(certificate.pc_min_eigenvalue, 0.0);
    EXPECT_NEAR(certificate.ac_max_real_part, -13.0, 1e-6);  // (s + 13)^2
    EXPECT_NEAR(certificate.ao_max_real_part, -40.0, 1e-6);  // (s + 40)^2

    runtime::Controller facade = make_controller(back);
    EXPECT_EQ(facade.scheme(), "observer_it2_fnn");
    EXPECT_EQ(facade.shape().states, 4);
    EXPECT_EQ(facade.shape().references, 6);
    EXPECT_EQ(facade.shape().inputs, 2);
    runtime::ObserverIt2FnnController<double> direct(a);
    EXPECT_GT(expect_bit_identical(facade, direct), 1.0);
  }
}

TEST(FrozenFileObserverIt2Fnn, StrictChecks) {
  const FrozenFile f = seed001_file();
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][1]["h_sets"] = nlohmann::json::array(); },
      "controller.channels[1].h_sets: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["f_sets"][1]["centre_r"] = {0.0}; },
      "controller.channels[0].f_sets[1].centre_r: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0].erase("theta_f0"); },
      "controller.channels[0].theta_f0: missing");
  expect_error(
      f, [](auto& j) { j["certificate"].erase("Qo"); }, "certificate.Qo: missing");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["theta_f0"].erase(55); },
      "controller.channels[0].theta_f0: expected 56 numbers, got 55");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][1]["g_inputs"].erase(3); },
      "controller.channels[1].g_inputs: expected 4 signal indices, one per set input, got 3");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"].erase(1); },
      "controller.channels: expected p = 2 channels (one per subsystem), got 1");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["Pc"] = {{1.0, 0.0}};
      },
      "controller.Pc: expected 2 rows, got 1");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["f_sets"][1]["wide"].erase(2); },
      "controller.channels[0].f_sets[1].wide: expected 3 widths, one per centre");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["f_inputs"][4] = 6; },
      "controller.channels[0].f_inputs[4]: must index z = [x_hat (p n), u_prev (p)], i.e. lie in "
      "[0, 5]");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["f_sets"][1]["wide"][2] = kNaN; },
      "controller.channels[0].f_sets[1].wide[2]: expected a finite number, got null (JSON cannot "
      "hold NaN");
  expect_error(
      f, [](auto& j) { j["controller"]["gamma_f"] = kNaN; },
      "controller.gamma_f: missing: the "
      "value is null");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["f_sets"][1]["narrow"][2] = 0.0; },
      "controller.channels[0].f_sets[1].narrow[2]: must be > 0, got 0");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][1]["g_sets"][0]["wide"][0] = 0.3; },
      "controller.channels[1].g_sets[0].wide[0]: must be >= narrow[0] = 0.4, got 0.3");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][0]["theta_f0"][55] = 1.5; },
      "controller.channels[0].theta_f0[55]: q must lie in [0, 1], got 1.5");
  expect_error(
      f, [](auto& j) { j["controller"]["channels"][1]["theta_g0"][0] = 0.1; },
      "controller.channels[1].theta_g0[0]: weight must lie in [0.3, 8], got 0.1");
  expect_error(
      f, [](auto& j) { j["controller"]["weight_g_max"] = 0.2; },
      "controller.weight_g_max: must be >= weight_g_min = 0.3, got 0.2");
  expect_error(
      f, [](auto& j) { j["controller"]["compensator"] = "fancy"; },
      "controller.compensator: 'fancy' is not one of: literal, exact, robust");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["channels"][0]["g_sets"] = nlohmann::json::array();
        j["controller"]["channels"][0]["g_inputs"] = nlohmann::json::array();
        j["controller"]["channels"][0]["theta_g0"] = nlohmann::json::array();
        j["controller"]["channels"][0]["known_g"] = 0.0;
      },
      "controller.channels[0].known_g: must be non-zero when g is known (g_sets is empty)");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["channels"][0]["g_sets"] = nlohmann::json::array();
        j["controller"]["channels"][0]["g_inputs"] = nlohmann::json::array();
      },
      "controller.channels[0].theta_g0: must be empty when g is known (g_sets is empty)");

  // The certificate: recomputed from kc, ko, Pc, Po and the stored Qc, Qo.
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["Pc"][0][0] = j["controller"]["Pc"][0][0].template get<double>() * 1.001;
      },
      "controller.Pc: does not solve Ac^T Pc + Pc Ac + Qc = 0 for the stored gains and "
      "certificate.Qc (relative residual");
  expect_error(
      f, [](auto& j) { j["controller"]["ko"][1] = 1700.0; },
      "controller.Po: does not solve Ao^T Po + Po Ao + Qo = 0");
  expect_error(
      f, [](auto& j) { j["certificate"]["Qc"][1][1] = 2.0; },
      "controller.Pc: does not solve Ac^T Pc + Pc Ac + Qc = 0");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["Pc"] = {{1.0, 2.0}, {2.0, 1.0}};
      },
      "controller.Pc: is not positive definite");
  expect_error(
      f, [](auto& j) { j["controller"]["Po"][0][1] = 5.0; }, "controller.Po: is not symmetric");
  expect_error(
      f,
      [](auto& j) {
        j["certificate"]["Qo"] = {{1.0, 0.0}, {0.0, -1.0}};
      },
      "certificate.Qo: must be symmetric positive definite");
  expect_error(
      f,
      [](auto& j) {
        j["certificate"]["pc_min_eigenvalue"] =
            2.0 * j["certificate"]["pc_min_eigenvalue"].template get<double>();
      },
      "certificate.pc_min_eigenvalue: states ");
  expect_error(
      f, [](auto& j) { j["certificate"]["ao_max_real_part"] = -20.0; },
      "certificate.ao_max_real_part: states -20 but the stored parameters give -");
  expect_error(
      f, [](auto& j) { j["certificate"]["po_relative_residual"] = 1e-3; },
      "certificate.po_relative_residual: must lie in [0, 1e-10], got 0.001");
  expect_checksum_mismatch(f, [](auto& j) { j["controller"]["Pc"][0][0] = 1.0; });
}

TEST(FrozenFileHybridPetriFnn, RoundTripAndRegistryAreBitExact) {
  runtime::HybridPetriFnnParams variant = examples::seed002_case1_params(0.6);
  variant.normalisation = runtime::UnfiredRuleNormalisation::kUnmasked;
  variant.projection = runtime::ImprovedProjectionMode::kPaperLiteral;
  variant.membership_form = runtime::GaussianForm::kHalfExponent;
  variant.output_limit = 30.0;
  variant.theta_d0.setConstant(0.5);
  for (const FrozenFile& f : {seed002_file(), freeze(variant)}) {
    EXPECT_EQ(f.scheme, "hybrid_petri_fnn");
    const std::string text = serialise(f);
    const FrozenFile back = parse(text, "mem");
    const auto& a = parameters<runtime::HybridPetriFnnParams>(f);
    const auto& b = parameters<runtime::HybridPetriFnnParams>(back);
    expect_equal(a, b);
    EXPECT_EQ(serialise(back), text);
    const auto& certificate = std::get<HybridPetriFnnCertificate>(back.certificate);
    EXPECT_NEAR(certificate.controller_max_real_part, -12.0, 1e-6);  // (s + 12)^2
    EXPECT_NEAR(certificate.observer_max_real_part, -30.0, 1e-6);    // (s + 30)^2
    EXPECT_EQ(to_json(back)["dimensions"]["rules"], 25);

    runtime::Controller facade = make_controller(back);
    EXPECT_EQ(facade.scheme(), "hybrid_petri_fnn");
    EXPECT_EQ(facade.shape().states, 2);
    EXPECT_EQ(facade.shape().references, 3);
    EXPECT_EQ(facade.shape().inputs, 1);
    runtime::HybridPetriFnnController<double> direct(a);
    EXPECT_GT(expect_bit_identical(facade, direct), 1.0);
  }
}

TEST(FrozenFileHybridPetriFnn, StrictChecks) {
  const FrozenFile f = seed002_file();
  expect_error(
      f, [](auto& j) { j["controller"]["band_f"]["width"] = 1.0; },
      "controller.band_f.width: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"].erase("alpha"); }, "controller.alpha: missing");
  expect_error(
      f, [](auto& j) { j["dimensions"].erase("order"); }, "dimensions.order: missing");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["theta_d0"][3] = {0.0, 0.0};
      },
      "controller.theta_d0[3]: expected 1 columns like row 0");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["initial_estimate"] = {0.1, 0.0, 0.0};
      },
      "controller.initial_estimate: expected 2 numbers, got 3");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["inputs"][1]["centres"].erase(4); },
      "controller.memberships.inputs[1].widths: expected 4 widths, one per centre");
  expect_error(
      f, [](auto& j) { j["controller"]["initial_estimate"][0] = kNaN; },
      "controller.initial_estimate[0]: expected a finite number, got null (JSON cannot hold NaN");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["inputs"][1]["widths"][0] = -0.5; },
      "controller.memberships.inputs[1].widths[0]: must be > 0");
  expect_error(
      f, [](auto& j) { j["controller"]["band_g"]["zeta"] = 2.5; },
      "controller.band_g.zeta: must lie in [1, 2], got 2.5");
  expect_error(
      f, [](auto& j) { j["controller"]["band_d"]["zeta"] = 0.9; },
      "controller.band_d.zeta: must lie in [1, 2], got 0.9");
  expect_error(
      f, [](auto& j) { j["controller"]["band_f"]["radius"] = 0.0; },
      "controller.band_f.radius: must be > 0, got 0");
  expect_error(
      f, [](auto& j) { j["controller"]["alpha"] = 1.2; },
      "controller.alpha: must lie in [0, 1], got 1.2");
  expect_error(
      f, [](auto& j) { j["controller"]["mu"] = 0.05; },
      "controller.mu: must be > eps_g = 0.1 (keeps the shifted gain away from 0), got 0.05");
  expect_error(
      f, [](auto& j) { j["controller"]["varpi"][0] = -0.05; },
      "controller.varpi[0]: must be >= 0, got -0.05");
  expect_error(
      f,
      [](auto& j) {
        for (auto& row : j["controller"]["theta_g0"])
          row[0] = 10.0;
      },
      "controller.theta_g0: column 0 has norm 50 > zeta * radius = 30 of band_g");
  expect_error(
      f, [](auto& j) { j["controller"]["normalisation"] = "masked"; },
      "controller.normalisation: 'masked' is not one of: masked_renormalised, "
      "masked_full_denominator, unmasked");
  // The certificate: both gain matrices Hurwitz, recomputed.
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["kc"] = {-144.0, 24.0};
      },
      "controller.kc: companion(kc) is not Hurwitz (largest real part of its eigenvalues");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["ko"] = {-60.0, 900.0};
      },
      "controller.ko: the observer matrix A - ko C^T is not Hurwitz");
  expect_error(
      f, [](auto& j) { j["certificate"]["observer_max_real_part"] = -31.0; },
      "certificate.observer_max_real_part: states -31 but the stored parameters give -");
  expect_error(
      f, [](auto& j) { j["certificate"]["extra"] = 1.0; }, "certificate.extra: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"]["memberships"]["inputs"][1]["shoulders"] = true; },
      "controller.memberships.inputs[1].shoulders: the Petri basis of hybrid_petri_fnn has no "
      "saturating outer sets");
  expect_checksum_mismatch(f, [](auto& j) { j["controller"]["band_g"]["zeta"] = 1.4; });
}

void expect_equal(const runtime::HInfinityTrackingParams& a,
                  const runtime::HInfinityTrackingParams& b) {
  EXPECT_EQ(a.sample_time, b.sample_time);
  EXPECT_SAME(a.feedback, b.feedback);
  EXPECT_SAME(a.bt_p, b.bt_p);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_SAME(a.eps, b.eps);
  EXPECT_SAME(a.gamma, b.gamma);
  EXPECT_EQ(a.a2, b.a2);
  EXPECT_EQ(a.a1, b.a1);
  EXPECT_EQ(a.a0, b.a0);
  EXPECT_EQ(a.b0, b.b0);
  const runtime::FuzzyNeuralPart &x = a.fuzzy_neural, &y = b.fuzzy_neural;
  EXPECT_EQ(x.enabled, y.enabled);
  expect_equal(x.partitions, y.partitions);
  EXPECT_EQ(x.membership_form, y.membership_form);
  EXPECT_EQ(x.law, y.law);
  EXPECT_EQ(x.initial_weight, y.initial_weight);
  EXPECT_EQ(x.initial_gain, y.initial_gain);
  EXPECT_EQ(x.alpha0, y.alpha0);
  EXPECT_EQ(x.k0, y.k0);
  EXPECT_EQ(x.filter_rate, y.filter_rate);
  EXPECT_EQ(x.b_hat, y.b_hat);
}

// The gyroscope example (eq. (54)) with two delay terms and the fuzzy-neural part on a 3 x 3 x 3
// grid with saturating outer sets.
runtime::HInfinityTrackingParams seed003_params(bool fuzzy_neural) {
  runtime::HInfinityTrackingParams p;
  p.eps = Eigen::Vector2d(0.8, 0.5);
  p.gamma = (Eigen::Matrix2d() << 2.0, 0.5, 0.5, 1.0).finished();
  if (fuzzy_neural) {
    runtime::FuzzyNeuralPart& f = p.fuzzy_neural;
    f.enabled = true;
    const std::vector<double> w(3, 0.1);
    f.partitions = {
        {{-0.2, 0.0, 0.2}, w, true}, {{-0.2, 0.0, 0.2}, w, true}, {{0.8, 1.0, 1.2}, w, true}};
    f.initial_weight = 2.0;
  }
  return p;
}

TEST(FrozenFileHInfinityTracking, RoundTripAndRegistryAreBitExact) {
  runtime::HInfinityTrackingParams gradient = seed003_params(true);
  gradient.fuzzy_neural.law = runtime::FuzzyNeuralLaw::kGradient;
  gradient.fuzzy_neural.membership_form = runtime::GaussianForm::kUnitExponent;
  for (const FrozenFile& f :
       {freeze(runtime::HInfinityTrackingParams{}), freeze(seed003_params(false)),
        freeze(seed003_params(true)), freeze(gradient)}) {
    EXPECT_EQ(f.scheme, "hinf_tracking");
    const std::string text = serialise(f);
    const FrozenFile back = parse(text, "mem");
    const auto& a = parameters<runtime::HInfinityTrackingParams>(f);
    const auto& b = parameters<runtime::HInfinityTrackingParams>(back);
    expect_equal(a, b);
    EXPECT_EQ(serialise(back), text);
    EXPECT_EQ(to_json(back)["dimensions"]["rules"], a.fuzzy_neural.enabled ? 27 : 0);
    // s^3 + 15 s^2 + 75 s + 125 = (s + 5)^3
    EXPECT_NEAR(
        std::get<HInfinityTrackingCertificate>(back.certificate).reference_model_max_real_part,
        -5.0, 1e-4);

    runtime::Controller facade = make_controller(back);
    EXPECT_EQ(facade.scheme(), "hinf_tracking");
    EXPECT_EQ(facade.shape().states, 3);
    EXPECT_EQ(facade.shape().references, 1);
    EXPECT_EQ(facade.shape().inputs, 1);
    runtime::HInfinityTrackingController direct(a);
    EXPECT_GT(expect_bit_identical(facade, direct), 1.0);
  }
}

TEST(FrozenFileHInfinityTracking, StrictChecks) {
  const FrozenFile f = freeze(seed003_params(true));
  expect_error(
      f, [](auto& j) { j["controller"]["reference_model"]["a3"] = 1.0; },
      "controller.reference_model.a3: unknown key");
  expect_error(
      f, [](auto& j) { j["controller"]["fuzzy_neural"].erase("law"); },
      "controller.fuzzy_neural.law: missing");
  expect_error(
      f, [](auto& j) { j["controller"]["eps"] = {0.8}; },
      "controller.eps: expected 2 numbers, got 1");
  expect_error(
      f, [](auto& j) { j["controller"]["gamma"] = {{2.0}}; },
      "controller.gamma: expected 2 rows, got 1");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["feedback"] = {15.0, 75.0};
      },
      "controller.feedback: expected 3 numbers, got 2");
  expect_error(
      f, [](auto& j) { j["controller"]["fuzzy_neural"]["memberships"]["inputs"].erase(2); },
      "controller.fuzzy_neural.memberships.inputs: expected 3 inputs (theta', theta, psi) when "
      "enabled, got 2");
  expect_error(
      f, [](auto& j) { j["dimensions"]["rules"] = 0; },
      "dimensions.rules: does not match the fuzzy-neural part");
  expect_error(
      f, [](auto& j) { j["controller"]["bt_p"][1] = kNaN; },
      "controller.bt_p[1]: expected a finite number, got null (JSON cannot hold NaN");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["fuzzy_neural"]["memberships"]["inputs"][2]["widths"][0] = 0.0;
      },
      "controller.fuzzy_neural.memberships.inputs[2].widths[0]: must be > 0");
  expect_error(
      f, [](auto& j) { j["controller"]["rho"] = 0.0; }, "controller.rho: must be > 0, got 0");
  expect_error(
      f, [](auto& j) { j["controller"]["eps"][1] = -0.5; },
      "controller.eps[1]: must be > 0, got -0.5");
  expect_error(
      f,
      [](auto& j) {
        j["controller"]["gamma"] = {{1.0, 2.0}, {2.0, 1.0}};
      },
      "controller.gamma: must be symmetric positive definite");
  expect_error(
      f, [](auto& j) { j["controller"]["fuzzy_neural"]["b_hat"] = 0.0; },
      "controller.fuzzy_neural.b_hat: must be non-zero");
  // The certificate: s^3 + 15 s^2 + 75 s + 2000 has roots with positive real part.
  expect_error(
      f, [](auto& j) { j["controller"]["reference_model"]["a0"] = 2000.0; },
      "controller.reference_model: s^3 + a2 s^2 + a1 s + a0 is not Hurwitz (largest real part of "
      "its roots ");
  expect_error(
      f, [](auto& j) { j["certificate"]["reference_model_max_real_part"] = -1.0; },
      "certificate.reference_model_max_real_part: states -1 but the stored parameters give -");
  expect_checksum_mismatch(f, [](auto& j) { j["controller"]["rho"] = 0.6; });
}

TEST(FrozenFileRegistry, SchemeParametersAndCertificateMustAgree) {
  FrozenFile f = seed002_file();
  f.scheme = "observer_it2_fnn";
  EXPECT_THROW(to_json(f), InputError);
  EXPECT_THROW(make_controller(f), InputError);
  f = seed002_file();
  f.certificate = MimoRegularisedFuzzyCertificate{};
  EXPECT_THROW(to_json(f), InputError);
  try {
    parameters<runtime::GpRobustFnnParams>(seed002_file(), "x.afc.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.afc.json: scheme: the file holds 'hybrid_petri_fnn', not 'gp_robust_fnn'");
  }
  // A file of one scheme relabelled as another is refused by the other's schema.
  expect_error(
      seed002_file(), [](auto& j) { j["scheme"] = "mimo_regularised_fuzzy"; },
      "dimensions.order: unknown key");
}

}  // namespace
}  // namespace afc::io

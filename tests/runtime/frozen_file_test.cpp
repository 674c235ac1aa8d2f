#include "afc/io/frozen_file.hpp"

#include <gtest/gtest.h>

#include "afc/design/gp_robust_fnn_design.hpp"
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
  const runtime::GpRobustFnnParams& a = f.controller;
  const runtime::GpRobustFnnParams& b = back.controller;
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

}  // namespace
}  // namespace afc::io

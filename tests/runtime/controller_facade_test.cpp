#include <gtest/gtest.h>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/runtime/controller.hpp"

namespace afc::io {
namespace {

TEST(ControllerFacade, RegistryBuildsTheSchemeAndStepsLikeIt) {
  design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  spec.grids = {{-0.5, 0.5, 3, 0.0}, {-0.5, 0.5, 3, 0.0}, {-50, 50, 3, 0.0}};
  FrozenFile file;
  file.controller = design::design_gp_robust_fnn(spec).params;

  runtime::Controller facade = make_controller(file);
  ASSERT_TRUE(facade.valid());
  EXPECT_EQ(facade.scheme(), "gp_robust_fnn");
  EXPECT_EQ(facade.shape().states, 2);
  EXPECT_EQ(facade.shape().references, 3);
  EXPECT_EQ(facade.shape().inputs, 1);
  runtime::GpRobustFnnController<double> direct(
      std::get<runtime::GpRobustFnnParams>(file.controller));
  for (int k = 0; k < 200; ++k) {
    const double x[] = {0.1 * std::sin(0.01 * k), 0.05};
    const double r[] = {0.0, 0.1, 0.0};
    double u = 0.0;
    facade.step(x, r, &u);
    EXPECT_EQ(u, direct.step(x, r));
    EXPECT_EQ(facade.faults(), direct.faults());
  }
  facade.reset();
  direct.reset();
  const double x[] = {0.3, 0.0}, r[] = {0.0, 0.0, 0.0};
  double u = 0.0;
  facade.step(x, r, &u);
  EXPECT_EQ(u, direct.step(x, r));

  file.scheme = "unknown";
  EXPECT_THROW(make_controller(file), InputError);
}

}  // namespace
}  // namespace afc::io

// Compiled by the ctest `runtime_standalone_cxx17` with only the C++17 standard library, Eigen and
// runtime/include on the include path: proves the embeddable core has no other dependency.
#include "afc/runtime/adaptation/generalized_projection.hpp"
#include "afc/runtime/adaptation/modifications.hpp"
#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/conditioning/regularised_inverse.hpp"
#include "afc/runtime/controller.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/math/companion.hpp"
#include "afc/runtime/membership/gaussian.hpp"
#include "afc/runtime/membership/shapes.hpp"
#include "afc/runtime/robust/variable_structure.hpp"
#include "afc/runtime/rules/grid_basis.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

template class afc::runtime::GpRobustFnnController<double>;
template class afc::runtime::GpRobustFnnController<float>;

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
#include "afc/runtime/schemes/feedback_linearisation.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"

template class afc::runtime::GpRobustFnnController<double>;
template class afc::runtime::GpRobustFnnController<float>;
#include "afc/runtime/adaptation/improved_projection.hpp"
#include "afc/runtime/conditioning/gain_guards.hpp"
#include "afc/runtime/math/filtered_error.hpp"
#include "afc/runtime/observers/error_observer.hpp"
#include "afc/runtime/petri/token_layer.hpp"
#include "afc/runtime/robust/adaptive_compensator.hpp"
#include "afc/runtime/robust/delta_term.hpp"
#include "afc/runtime/robust/hinf_term.hpp"
#include "afc/runtime/type2/simplified_interval_fnn.hpp"
#include "afc/runtime/type2/type_reduction.hpp"

template class afc::runtime::SimplifiedIntervalFnn<float>;
template class afc::runtime::ErrorObserver<float>;
template class afc::runtime::HInfinityDelayTerm<float>;
#include "afc/runtime/conditioning/mu_switched_solve.hpp"
#include "afc/runtime/petri/petri_basis.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"
#include "afc/runtime/schemes/pd_control.hpp"

template class afc::runtime::HybridPetriFnnController<float>;
template class afc::runtime::ObserverIt2FnnController<float>;
template class afc::runtime::MimoRegularisedFuzzyController<float>;

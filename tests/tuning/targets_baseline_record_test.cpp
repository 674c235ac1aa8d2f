// TEMPORARY (helper "targets"): records every target's case costs, to be removed before the report.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "afc/examples/tuning_targets.hpp"
#include "afc/tuning/target.hpp"

TEST(TargetsBaselineRecord, Write) {
  const char* path = std::getenv("AFC_RECORD_COSTS");
  if (path == nullptr)
    GTEST_SKIP();
  FILE* out = std::fopen(path, "w");
  for (const auto& example : afc::examples::tuning_examples()) {
    const auto target = example.make_target();
    afc::tuning::TargetTuning s = example.default_settings();
    s.threads = 2;
    const auto params = target->parameters();
    std::vector<std::vector<double>> points = {target->initial_values()};
    for (double f : {0.25, 0.8}) {
      std::vector<double> v(params.size());
      for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = params[i].from_unit(f);
      points.push_back(v);
    }
    for (std::size_t p = 0; p < points.size(); ++p) {
      const auto e = afc::tuning::evaluate_target(*target, s, points[p], false);
      std::fprintf(out, "%s point %zu valid %d cost %.17g\n", example.name.c_str(), p, e.valid, e.cost);
      for (std::size_t k = 0; k < e.case_costs.size(); ++k)
        std::fprintf(out, "  case %zu cost %.17g ise %.17g maxu %.17g energy %.17g\n", k,
                     e.case_costs[k], e.runs[k].metrics.ise, e.runs[k].metrics.max_abs_u,
                     e.runs[k].metrics.control_energy);
      std::fflush(out);
    }
    const auto names = target->case_names();
    for (const auto& n : names)
      std::fprintf(out, "  name %s\n", n.c_str());
    std::fprintf(out, "  frozen %zu\n", std::hash<std::string>()(afc::io::serialise(target->freeze(points[0]))));
  }
  std::fclose(out);
}

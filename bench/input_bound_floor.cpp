// How low can any controller bring seed 004's case-0 cost with |tau_i| <= u_M? The tuning target
// seed004_two_link_robot prices a run by 1e4 * ISE + 1e-3 * (1/10 s) * int |tau|^2 over 10 s, the
// two-link arm starting at q(0) = (0.5, 0.25), q'(0) = 0 while y_d = sin t. Both integrands are
// non-negative, so the same cost over the first T seconds, minimised over every torque history
// with |tau_i(t)| <= u_M, is a floor for the 10 s cost of every controller, adaptive or not.
//
// The minimisation is an open-loop optimal control problem, solved here by direct single shooting:
// piecewise-constant torques on N segments of [0, T], the arm and both cost integrals by RK4 with
// the segment grid as step grid (several RK4 steps per segment), bounds |tau_i| <= u_M, NLopt's
// bounded L-BFGS with central-difference gradients (a perturbation of segment k changes only the
// trajectory after it, so each difference re-simulates from the stored state at segment k).
// Restricting torques to N segments can only raise the minimum: the printed values approach the
// floor from above as N grows, and the table shows how fast.
//
// Usage: input_bound_floor [--horizon T] [--bound U]
#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "afc/design/plants/robots.hpp"

namespace {

constexpr double kIseWeight = 1.0e4;
constexpr double kEffortWeight = 1.0e-3;
constexpr double kDuration = 10.0;  // the effort term is a mean over the case's 10 s

struct Problem {
  afc::design::PlanarArm arm{afc::design::PlanarArmParams::seed004()};
  double horizon = 1.0;
  int segments = 100;
  int steps_per_segment = 4;

  double segment_length() const { return horizon / segments; }
};

// State of the augmented system: [q1, q1', q2, q2', cost integral].
using State = std::array<double, 5>;

State derivative(const Problem& p, double t, const State& s, const double* tau) {
  double dx[4];
  afc::design::PlantInput in;
  in.t = t;
  in.u = tau;
  p.arm.derivative(s.data(), in, dx);
  const double r = std::sin(t);
  const double e1 = r - s[0], e2 = r - s[2];
  const double running = kIseWeight * (e1 * e1 + e2 * e2) +
                         kEffortWeight / kDuration * (tau[0] * tau[0] + tau[1] * tau[1]);
  return {dx[0], dx[1], dx[2], dx[3], running};
}

State advance_segment(const Problem& p, int k, State s, const double* tau) {
  const double h = p.segment_length() / p.steps_per_segment;
  double t = k * p.segment_length();
  for (int i = 0; i < p.steps_per_segment; ++i) {
    auto add = [](const State& a, const State& b, double c) {
      State out;
      for (std::size_t j = 0; j < out.size(); ++j)
        out[j] = a[j] + c * b[j];
      return out;
    };
    const State k1 = derivative(p, t, s, tau);
    const State k2 = derivative(p, t + 0.5 * h, add(s, k1, 0.5 * h), tau);
    const State k3 = derivative(p, t + 0.5 * h, add(s, k2, 0.5 * h), tau);
    const State k4 = derivative(p, t + h, add(s, k3, h), tau);
    for (std::size_t j = 0; j < s.size(); ++j)
      s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    t = (k * p.steps_per_segment + i + 1) * h;
  }
  return s;
}

// Torques are laid out [tau_1(seg 0), tau_2(seg 0), tau_1(seg 1), ...].
double cost_from(const Problem& p, int first, const State& start, const double* torques) {
  State s = start;
  for (int k = first; k < p.segments; ++k)
    s = advance_segment(p, k, s, torques + 2 * k);
  return s[4];
}

struct Evaluator {
  const Problem* problem;
  std::vector<State> boundary;  // state at the start of each segment, for the current point
  long simulations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& ev = *static_cast<Evaluator*>(data);
  const Problem& p = *ev.problem;
  ev.boundary.assign(static_cast<std::size_t>(p.segments) + 1, State{});
  ev.boundary[0] = {0.5, 0.0, 0.25, 0.0, 0.0};
  for (int k = 0; k < p.segments; ++k)
    ev.boundary[k + 1] = advance_segment(p, k, ev.boundary[k], x + 2 * k);
  ++ev.simulations;
  const double value = ev.boundary.back()[4];
  if (grad != nullptr) {
    std::vector<double> probe(x, x + n);
    for (unsigned i = 0; i < n; ++i) {
      const int k = static_cast<int>(i / 2);
      const double step = 1e-5 * std::max(1.0, std::abs(x[i]));
      probe[i] = x[i] + step;
      const double up = cost_from(p, k, ev.boundary[k], probe.data());
      probe[i] = x[i] - step;
      const double down = cost_from(p, k, ev.boundary[k], probe.data());
      probe[i] = x[i];
      grad[i] = (up - down) / (2.0 * step);
      ev.simulations += 2;
    }
  }
  return value;
}

struct Floor {
  double cost = 0.0;
  double ise = 0.0;
  int evaluations = 0;
  double seconds = 0.0;
  std::vector<double> torques;
};

// Starts from `start` (torques per segment, interpolated from a coarser solution).
Floor minimise(const Problem& p, double bound, const std::vector<double>& start) {
  const auto t0 = std::chrono::steady_clock::now();
  const unsigned n = static_cast<unsigned>(2 * p.segments);
  nlopt::opt opt(nlopt::LD_LBFGS, n);
  opt.set_lower_bounds(std::vector<double>(n, -bound));
  opt.set_upper_bounds(std::vector<double>(n, bound));
  Evaluator ev{&p, {}, 0};
  opt.set_min_objective(objective, &ev);
  opt.set_ftol_rel(1e-12);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(3000);
  std::vector<double> x = start;
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    value = opt.last_optimum_value();
  }
  Floor f;
  f.cost = objective(n, x.data(), nullptr, &ev);
  f.evaluations = opt.get_numevals();
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.torques = x;
  // The ISE part alone, for the table: the same trajectory priced without the effort term.
  State s = {0.5, 0.0, 0.25, 0.0, 0.0};
  double effort = 0.0;
  for (int k = 0; k < p.segments; ++k) {
    s = advance_segment(p, k, s, x.data() + 2 * k);
    effort += p.segment_length() * (x[2 * k] * x[2 * k] + x[2 * k + 1] * x[2 * k + 1]);
  }
  f.ise = (f.cost - kEffortWeight / kDuration * effort) / kIseWeight;
  return f;
}

// Torque per segment of a grid `factor` times finer.
std::vector<double> refine(const std::vector<double>& coarse, int factor) {
  std::vector<double> fine;
  for (std::size_t k = 0; k < coarse.size() / 2; ++k)
    for (int j = 0; j < factor; ++j) {
      fine.push_back(coarse[2 * k]);
      fine.push_back(coarse[2 * k + 1]);
    }
  return fine;
}

}  // namespace

int main(int argc, char** argv) {
  double horizon = 1.0, bound = 150.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--horizon") == 0 && i + 1 < argc) {
      horizon = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--bound") == 0 && i + 1 < argc) {
      bound = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: input_bound_floor [--horizon T] [--bound U]\n");
      return 2;
    }
  }
  if (!(horizon > 0.0 && horizon <= 10.0) || !(bound > 0.0)) {
    std::fprintf(stderr, "input_bound_floor: need 0 < T <= 10 and U > 0\n");
    return 2;
  }
  std::printf(
      "seed 004, case 0: floor of 1e4 ISE + 1e-3 mean |tau|^2 over [0, %g] s, |tau_i| <= %g\n",
      horizon, bound);
  std::printf("%-10s %-12s %-14s %-12s %-8s %s\n", "segments", "segment ms", "cost floor",
              "ISE part", "evals", "seconds");
  std::vector<double> start(2 * 25, 0.0);
  for (int segments : {25, 50, 100, 200, 400}) {
    Problem p;
    p.horizon = horizon;
    p.segments = segments;
    p.steps_per_segment = std::max(1, static_cast<int>(std::ceil(horizon / segments / 5e-4)));
    if (static_cast<int>(start.size()) != 2 * segments)
      start = refine(start, segments / (static_cast<int>(start.size()) / 2));
    const Floor f = minimise(p, bound, start);
    std::printf("%-10d %-12.4g %-14.8g %-12.6g %-8d %.1f\n", segments,
                1e3 * p.segment_length(), f.cost, f.ise, f.evaluations, f.seconds);
    std::fflush(stdout);
    start = f.torques;
  }
  return 0;
}

#include "afc/io/header_export.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace afc::io {
namespace {

std::string number(double v) {
  if (std::isinf(v))
    return v > 0 ? "std::numeric_limits<double>::infinity()"
                 : "-std::numeric_limits<double>::infinity()";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string s = buffer;
  if (s.find_first_of(".eEn") == std::string::npos)
    s += ".0";
  return s;
}

std::string list(const std::vector<double>& values) {
  std::ostringstream out;
  out << "{";
  for (std::size_t i = 0; i < values.size(); ++i)
    out << (i ? ", " : "") << number(values[i]);
  out << "}";
  return out.str();
}

std::string list(const std::vector<int>& values) {
  std::ostringstream out;
  out << "{";
  for (std::size_t i = 0; i < values.size(); ++i)
    out << (i ? ", " : "") << values[i];
  out << "}";
  return out.str();
}

/// Writes the statements that set the members of one object (`p`, or a channel `c` inside a
/// block), one per line, at a fixed indentation.
class Emitter {
 public:
  Emitter(std::ostringstream& out, std::string indent, std::string object)
      : out_(out), indent_(std::move(indent)), object_(std::move(object)) {}

  /// `member = code;` with `code` a C++ expression.
  void code(const std::string& member, const std::string& expression) {
    out_ << indent_ << object_ << "." << member << " = " << expression << ";\n";
  }
  void set(const std::string& member, double value) { code(member, number(value)); }
  void set(const std::string& member, int value) { code(member, std::to_string(value)); }
  void flag(const std::string& member, bool value) { code(member, value ? "true" : "false"); }

  /// `member.resize(n)` (dynamic size only) and the comma initialiser (when not empty).
  template <typename Derived>
  void vector(const std::string& member, const Eigen::MatrixBase<Derived>& v) {
    if constexpr (Derived::SizeAtCompileTime == Eigen::Dynamic)
      out_ << indent_ << object_ << "." << member << ".resize(" << v.size() << ");\n";
    if (v.size() == 0)
      return;
    out_ << indent_ << object_ << "." << member << " << ";
    for (Eigen::Index i = 0; i < v.size(); ++i)
      out_ << (i ? ", " : "") << number(v[i]);
    out_ << ";\n";
  }

  /// `member.resize(rows, cols)` and the comma initialiser, row by row (when not empty).
  void matrix(const std::string& member, const Eigen::MatrixXd& m) {
    out_ << indent_ << object_ << "." << member << ".resize(" << m.rows() << ", " << m.cols()
         << ");\n";
    if (m.size() == 0)
      return;
    out_ << indent_ << object_ << "." << member << " << ";
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j)
        out_ << (i || j ? ", " : "") << number(m(i, j));
    out_ << ";\n";
  }

  void partitions(const std::string& member, const std::vector<runtime::InputPartition>& parts) {
    for (const auto& part : parts) {
      out_ << indent_ << object_ << "." << member << ".push_back({" << list(part.centres) << ", "
           << list(part.widths) << (part.shoulders ? ", true" : "") << "});\n";
    }
  }

  void pair_sets(const std::string& member, const std::vector<runtime::PairPartition>& sets) {
    for (const auto& s : sets) {
      out_ << indent_ << object_ << "." << member << ".push_back({" << list(s.centre_p) << ", "
           << list(s.centre_q) << ", " << list(s.narrow) << ", " << list(s.wide) << "});\n";
    }
  }

  std::ostringstream& out() { return out_; }
  const std::string& indent() const { return indent_; }

 private:
  std::ostringstream& out_;
  std::string indent_;
  std::string object_;
};

std::string enum_value(const char* type, const char* value) {
  return std::string("afc::runtime::") + type + "::" + value;
}

std::string enum_name(runtime::GaussianForm f) {
  return enum_value("GaussianForm",
                    f == runtime::GaussianForm::kUnitExponent ? "kUnitExponent" : "kHalfExponent");
}

std::string enum_name(runtime::AdaptationLaw law) {
  return enum_value("AdaptationLaw", law == runtime::AdaptationLaw::kGradient
                                         ? "kGradient"
                                         : "kGeneralizedProjection");
}

std::string enum_name(runtime::NominalPoint p) {
  const char* value = "kAffine";
  switch (p) {
    case runtime::NominalPoint::kAffine:
      value = "kAffine";
      break;
    case runtime::NominalPoint::kPreviousSample:
      value = "kPreviousSample";
      break;
    case runtime::NominalPoint::kPreviousInput:
      value = "kPreviousInput";
      break;
    case runtime::NominalPoint::kFixed:
      value = "kFixed";
      break;
  }
  return enum_value("NominalPoint", value);
}

std::string enum_name(runtime::CompensatorForm f) {
  const char* value = "kExact";
  switch (f) {
    case runtime::CompensatorForm::kLiteral:
      value = "kLiteral";
      break;
    case runtime::CompensatorForm::kExact:
      value = "kExact";
      break;
    case runtime::CompensatorForm::kRobust:
      value = "kRobust";
      break;
  }
  return enum_value("CompensatorForm", value);
}

std::string enum_name(runtime::ObservationErrorSignal s) {
  return enum_value("ObservationErrorSignal",
                    s == runtime::ObservationErrorSignal::kOracle ? "kOracle" : "kOutputOnly");
}

std::string enum_name(runtime::UnfiredRuleNormalisation n) {
  const char* value = "kMaskedRenormalised";
  switch (n) {
    case runtime::UnfiredRuleNormalisation::kMaskedRenormalised:
      value = "kMaskedRenormalised";
      break;
    case runtime::UnfiredRuleNormalisation::kMaskedFullDenominator:
      value = "kMaskedFullDenominator";
      break;
    case runtime::UnfiredRuleNormalisation::kUnmasked:
      value = "kUnmasked";
      break;
  }
  return enum_value("UnfiredRuleNormalisation", value);
}

std::string enum_name(runtime::ImprovedProjectionMode m) {
  return enum_value("ImprovedProjectionMode", m == runtime::ImprovedProjectionMode::kRecommended
                                                  ? "kRecommended"
                                                  : "kPaperLiteral");
}

std::string enum_name(runtime::FuzzyNeuralLaw law) {
  return enum_value("FuzzyNeuralLaw",
                    law == runtime::FuzzyNeuralLaw::kComposite ? "kComposite" : "kGradient");
}

std::string band(const runtime::ProjectionBand& b) {
  return "{" + number(b.radius) + ", " + number(b.zeta) + "}";
}

// The statements of each scheme's body, every member in declaration order. They set every member,
// so the header does not depend on the runtime's defaults.

void body(Emitter& e, const runtime::GpRobustFnnParams& c) {
  e.set("order", c.order);
  e.set("sample_time", c.sample_time);
  e.code("membership_form", enum_name(c.membership_form));
  e.partitions("partitions", c.partitions);
  e.vector("kappa", c.kappa);
  e.matrix("lyapunov_p", c.lyapunov_p);
  e.matrix("lyapunov_q", c.lyapunov_q);
  e.matrix("initial_consequents", c.initial_consequents);
  e.code("law", enum_name(c.law));
  e.set("learning_rate", c.learning_rate);
  e.set("zeta", c.zeta);
  e.vector("radii", c.radii);
  e.flag("clip_to_outer_radius", c.clip_to_outer_radius);
  e.set("switching_gain", c.switching_gain);
  e.set("boundary_layer", c.boundary_layer);
  e.set("b_hat_floor", c.b_hat_floor);
  e.flag("b_hat_projection", c.b_hat_projection);
  e.code("nominal_point", enum_name(c.nominal_point));
  if (c.nominal_point == runtime::NominalPoint::kFixed) {
    e.vector("fixed_x0", c.fixed_x0);
    e.set("fixed_u0", c.fixed_u0);
  }
  e.set("output_limit", c.output_limit);
}

void body(Emitter& e, const runtime::MimoRegularisedFuzzyParams& c) {
  e.set("outputs", c.outputs);
  e.set("sample_time", c.sample_time);
  e.partitions("partitions", c.partitions);
  e.code("membership_form", enum_name(c.membership_form));
  e.vector("lambda", c.lambda);
  e.vector("k0", c.k0);
  e.matrix("theta_f0", c.theta_f0);
  e.matrix("theta_g0", c.theta_g0);
  e.set("eta_f", c.eta_f);
  e.set("eta_g", c.eta_g);
  e.set("eta_0", c.eta_0);
  e.set("delta0", c.delta0);
  e.set("eps0", c.eps0);
  e.vector("epsbar_f", c.epsbar_f);
  e.matrix("epsbar_g", c.epsbar_g);
  e.set("input_bound", c.input_bound);
  e.set("guard", c.guard);
}

void body(Emitter& e, const runtime::ObserverIt2FnnParams& c) {
  e.set("subsystems", c.subsystems);
  e.set("order", c.order);
  e.set("sample_time", c.sample_time);
  e.vector("kc", c.kc);
  e.vector("ko", c.ko);
  e.matrix("pc", c.pc);
  e.matrix("po", c.po);
  for (const auto& ch : c.channels) {
    e.out() << e.indent() << "{\n";
    Emitter channel(e.out(), e.indent() + "  ", "c");
    e.out() << e.indent() << "  afc::runtime::ObserverIt2FnnChannel c;\n";
    channel.pair_sets("f_sets", ch.f_sets);
    channel.pair_sets("g_sets", ch.g_sets);
    channel.code("f_inputs", list(ch.f_inputs));
    channel.code("g_inputs", list(ch.g_inputs));
    channel.vector("theta_f0", ch.theta_f0);
    channel.vector("theta_g0", ch.theta_g0);
    channel.set("known_g", ch.known_g);
    e.out() << e.indent() << "  p.channels.push_back(c);\n" << e.indent() << "}\n";
  }
  e.set("gamma_f", c.gamma_f);
  e.set("gamma_g", c.gamma_g);
  e.set("gamma_ef", c.gamma_ef);
  e.set("gamma_eg", c.gamma_eg);
  e.set("gamma_d", c.gamma_d);
  e.set("eps", c.eps);
  e.set("bound_cap", c.bound_cap);
  e.set("weight_f_limit", c.weight_f_limit);
  e.set("weight_g_min", c.weight_g_min);
  e.set("weight_g_max", c.weight_g_max);
  e.code("compensator", enum_name(c.compensator));
  e.set("smoothing", c.smoothing);
  e.code("error_signal", enum_name(c.error_signal));
  e.set("output_limit", c.output_limit);
}

void body(Emitter& e, const runtime::HybridPetriFnnParams& c) {
  e.set("outputs", c.outputs);
  e.set("order", c.order);
  e.set("sample_time", c.sample_time);
  e.partitions("partitions", c.partitions);
  e.code("membership_form", enum_name(c.membership_form));
  e.code("normalisation", enum_name(c.normalisation));
  e.set("k_a", c.k_a);
  e.set("k_b", c.k_b);
  e.vector("kc", c.kc);
  e.vector("ko", c.ko);
  e.vector("initial_estimate", c.initial_estimate);
  e.set("alpha", c.alpha);
  e.set("gamma_f", c.gamma_f);
  e.set("gamma_g", c.gamma_g);
  e.set("gamma_d", c.gamma_d);
  e.code("band_f", band(c.band_f));
  e.code("band_g", band(c.band_g));
  e.code("band_d", band(c.band_d));
  e.code("projection", enum_name(c.projection));
  e.set("mu", c.mu);
  e.set("eps_g", c.eps_g);
  e.vector("rho", c.rho);
  e.vector("varpi", c.varpi);
  e.matrix("theta_f0", c.theta_f0);
  e.matrix("theta_g0", c.theta_g0);
  e.matrix("theta_d0", c.theta_d0);
  e.set("output_limit", c.output_limit);
}

void body(Emitter& e, const runtime::HInfinityTrackingParams& c) {
  e.set("sample_time", c.sample_time);
  e.vector("feedback", c.feedback);
  e.vector("bt_p", c.bt_p);
  e.set("rho", c.rho);
  e.vector("eps", c.eps);
  e.matrix("gamma", c.gamma);
  e.set("a2", c.a2);
  e.set("a1", c.a1);
  e.set("a0", c.a0);
  e.set("b0", c.b0);
  const runtime::FuzzyNeuralPart& f = c.fuzzy_neural;
  e.flag("fuzzy_neural.enabled", f.enabled);
  e.partitions("fuzzy_neural.partitions", f.partitions);
  e.code("fuzzy_neural.membership_form", enum_name(f.membership_form));
  e.code("fuzzy_neural.law", enum_name(f.law));
  e.set("fuzzy_neural.initial_weight", f.initial_weight);
  e.set("fuzzy_neural.initial_gain", f.initial_gain);
  e.set("fuzzy_neural.alpha0", f.alpha0);
  e.set("fuzzy_neural.k0", f.k0);
  e.set("fuzzy_neural.filter_rate", f.filter_rate);
  e.set("fuzzy_neural.b_hat", f.b_hat);
}

// The C++ names of each scheme's parameters and controller.
struct SchemeTypes {
  const char* params;
  const char* controller;
};

SchemeTypes types_of(const runtime::GpRobustFnnParams&) {
  return {"GpRobustFnnParams", "GpRobustFnnController<double>"};
}
SchemeTypes types_of(const runtime::MimoRegularisedFuzzyParams&) {
  return {"MimoRegularisedFuzzyParams", "MimoRegularisedFuzzyController<double>"};
}
SchemeTypes types_of(const runtime::ObserverIt2FnnParams&) {
  return {"ObserverIt2FnnParams", "ObserverIt2FnnController<double>"};
}
SchemeTypes types_of(const runtime::HybridPetriFnnParams&) {
  return {"HybridPetriFnnParams", "HybridPetriFnnController<double>"};
}
SchemeTypes types_of(const runtime::HInfinityTrackingParams&) {
  return {"HInfinityTrackingParams", "HInfinityTrackingController"};
}

}  // namespace

std::string export_cpp_header(const FrozenFile& file, const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    throw std::invalid_argument("header name must be a C++ identifier");
  }
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      throw std::invalid_argument("header name must be a C++ identifier");
  }
  // to_json also checks that scheme, parameters and certificate agree.
  const std::string checksum = to_json(file)["checksum"].get<std::string>();
  const std::string scheme = scheme_name(file.controller);
  std::ostringstream out;
  std::visit(
      [&](const auto& c) {
        const SchemeTypes t = types_of(c);
        out << "// Generated by afc export from a frozen parameter file (" << checksum << ").\n"
            << "// Do not edit: regenerate it from the .afc.json file instead.\n"
            << "#pragma once\n\n#include <limits>\n\n#include \"afc/runtime/schemes/" << scheme
            << ".hpp\"\n\n"
            << "inline constexpr const char* " << name << "_checksum = \"" << checksum << "\";\n\n"
            << "/// The frozen " << scheme
            << " controller: construct afc::runtime::" << t.controller << "\n"
            << "/// from this (once, at start-up; it allocates) and call step() at "
            << number(c.sample_time) << " s.\n"
            << "inline afc::runtime::" << t.params << " " << name << "() {\n"
            << "  afc::runtime::" << t.params << " p;\n";
        Emitter e(out, "  ", "p");
        body(e, c);
        out << "  return p;\n}\n";
      },
      file.controller);
  return out.str();
}

}  // namespace afc::io

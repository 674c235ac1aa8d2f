#include "afc/design/plants/equation_plant.hpp"

#include <muParser.h>

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace afc::design {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw std::invalid_argument(field + ": " + reason);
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

// Checked before CompanionPlant's constructor sees them, so that its messages (which name no
// config field) never reach a user.
std::vector<int> checked_degrees(const EquationPlantSpec& spec) {
  if (spec.relative_degrees.empty() || spec.relative_degrees.size() > 16)
    fail("relative_degrees", "needs 1 to 16 outputs");
  for (int r : spec.relative_degrees) {
    if (r < 1 || r > 64)
      fail("relative_degrees", "each relative degree must lie in [1, 64]");
  }
  if (spec.inputs < 1 || spec.relative_degrees.size() * static_cast<std::size_t>(spec.inputs) > 64)
    fail("inputs", "needs 1 input or more, and at most 64 gain entries G_ij");
  return spec.relative_degrees;
}

// A '=' that is not part of ==, !=, <= or >= is muparser's assignment, which would write into the
// evaluator's copy of the state.
std::ptrdiff_t assignment_position(const std::string& e) {
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (e[k] != '=')
      continue;
    const char before = k > 0 ? e[k - 1] : ' ';
    const char after = k + 1 < e.size() ? e[k + 1] : ' ';
    if (after == '=') {
      ++k;  // the first half of ==
      continue;
    }
    if (before != '<' && before != '>' && before != '!')
      return static_cast<std::ptrdiff_t>(k);
  }
  return -1;
}

// muparser's message without its own " at position N" tail (positions are re-counted from 1).
std::string reason_of(const mu::ParserError& e) {
  std::string message = e.GetMsg();
  const auto at = message.find(" at position");
  if (at != std::string::npos)
    message.erase(at);
  const auto found = message.find(" found");
  if (found != std::string::npos && at != std::string::npos)
    message.erase(found);
  if (!message.empty() && message.back() == '.')
    message.pop_back();
  if (!message.empty())
    message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
  return message;
}

std::string describe(const mu::ParserError& e) {
  const int pos = e.GetPos();
  const std::string where = pos >= 0 ? " at position " + std::to_string(pos + 1) : "";
  switch (e.GetCode()) {
    case mu::ecUNASSIGNABLE_TOKEN: {
      const std::string& token = e.GetToken();
      std::string hint;
      if (token == "u" || token == "d")
        hint = " (the input and the disturbance enter as F + G u + d: write F and G without them)";
      return "unknown name '" + token + "'" + where + hint;
    }
    case mu::ecEMPTY_EXPRESSION:
      return "the expression is empty";
    case mu::ecUNEXPECTED_EOF:
      return "unexpected end of the expression" + where;
    default:
      return reason_of(e) + where;
  }
}

}  // namespace

/// One compiled copy of every expression with its own variable storage (the parsers hold pointers
/// into state_ and time_, so an Evaluator never moves: it lives behind a unique_ptr).
class EquationPlant::Evaluator {
 public:
  explicit Evaluator(const EquationPlant& plant)
      : state_(static_cast<std::size_t>(plant.state_dimension()), 0.0) {
    const EquationPlantSpec& spec = plant.spec_;
    const int p = plant.output_count(), m = plant.input_dimension();
    drift_.reserve(static_cast<std::size_t>(p));  // no reallocation: parsers are set up in place
    gain_.reserve(static_cast<std::size_t>(p * m));
    for (int i = 0; i < p; ++i)
      compile(drift_, spec, spec.drift[static_cast<std::size_t>(i)], plant.drift_field(i));
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < m; ++j) {
        compile(gain_, spec, spec.input_gain[static_cast<std::size_t>(i * m + j)],
                plant.input_gain_field(i, j));
      }
    }
  }
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  void evaluate(double t, const double* x, double* f, double* g) {
    time_ = t;
    for (std::size_t k = 0; k < state_.size(); ++k)
      state_[k] = x[k];
    if (f) {
      for (std::size_t i = 0; i < drift_.size(); ++i)
        f[i] = drift_[i].Eval();
    }
    if (g) {
      for (std::size_t k = 0; k < gain_.size(); ++k)
        g[k] = gain_[k].Eval();
    }
  }

 private:
  void compile(std::vector<mu::Parser>& into, const EquationPlantSpec& spec,
               const std::string& expression, const std::string& field) {
    const std::ptrdiff_t assignment = assignment_position(expression);
    if (assignment >= 0) {
      fail(field, "assignment ('=') at position " + std::to_string(assignment + 1) +
                      " is not allowed (use == to compare)");
    }
    mu::Parser& parser = into.emplace_back();
    try {
      for (std::size_t k = 0; k < state_.size(); ++k)
        parser.DefineVar(spec.state_names[k], &state_[k]);
      parser.DefineVar("t", &time_);
      bool pi_taken = false;
      for (const auto& [name, value] : spec.constants) {
        parser.DefineConst(name, value);
        pi_taken = pi_taken || name == "pi";
      }
      for (const auto& name : spec.state_names)
        pi_taken = pi_taken || name == "pi";
      if (!pi_taken)
        parser.DefineConst("pi", 3.14159265358979323846);
      parser.SetExpr(expression);
      // muparser compiles to bytecode on the first evaluation; do it now, once, so that errors
      // surface here and later calls only run the bytecode.
      parser.Eval();
    } catch (const mu::ParserError& e) {
      fail(field, describe(e));
    }
    if (parser.GetNumResults() != 1) {
      fail(field, "expected one expression, found " + std::to_string(parser.GetNumResults()) +
                      " separated by commas");
    }
  }

  std::vector<double> state_;
  double time_ = 0.0;
  std::vector<mu::Parser> drift_, gain_;
};

EquationPlant::EquationPlant(EquationPlantSpec spec)
    : CompanionPlant(checked_degrees(spec), spec.inputs), spec_(std::move(spec)) {
  const int n = state_dimension(), p = output_count(), m = input_dimension();
  if (spec_.state_names.empty()) {
    for (int k = 0; k < n; ++k)
      spec_.state_names.push_back("x" + std::to_string(k + 1));
  }
  if (spec_.state_names.size() != static_cast<std::size_t>(n)) {
    fail("states", "expected " + std::to_string(n) + " names (one per state), got " +
                       std::to_string(spec_.state_names.size()));
  }
  if (spec_.drift.size() != static_cast<std::size_t>(p))
    fail("f", "expected " + std::to_string(p) + " expressions (one per output)");
  if (spec_.input_gain.size() != static_cast<std::size_t>(p * m)) {
    fail("g", "expected " + std::to_string(p) + " x " + std::to_string(m) +
                  " expressions (one per output and input)");
  }

  // Names: identifiers, no two alike, none that is t or a muparser function.
  const mu::Parser reference;
  const mu::funmap_type& functions = reference.GetFunDef();
  const mu::valmap_type& builtin_constants = reference.GetConst();
  std::vector<std::string> seen{"t"};
  const auto check_name = [&](const std::string& name, const std::string& field) {
    if (!is_identifier(name))
      fail(field,
           "'" + name + "' is not a name (letters, digits and _, not starting with a digit)");
    if (functions.count(name) != 0)
      fail(field, "'" + name + "' is the name of a function");
    if (builtin_constants.count(name) != 0)
      fail(field, "'" + name + "' is a built-in constant");
    for (const auto& other : seen) {
      if (other == name) {
        fail(field, name == "t" ? "'t' is the time" : "'" + name + "' is defined twice");
      }
    }
    seen.push_back(name);
  };
  for (std::size_t k = 0; k < spec_.state_names.size(); ++k)
    check_name(spec_.state_names[k], "states[" + std::to_string(k) + "]");
  for (const auto& [name, value] : spec_.constants) {
    const std::string field = "constants." + name;
    check_name(name, field);
    if (!std::isfinite(value))
      fail(field, "must be a finite number");
  }

  slots_[0].evaluator = std::make_unique<Evaluator>(*this);
}

EquationPlant::~EquationPlant() = default;

std::string EquationPlant::drift_field(int i) const {
  return output_count() == 1 ? std::string("f") : "f[" + std::to_string(i) + "]";
}

std::string EquationPlant::input_gain_field(int i, int j) const {
  if (output_count() == 1 && input_dimension() == 1)
    return "g";
  return "g[" + std::to_string(i) + "][" + std::to_string(j) + "]";
}

void EquationPlant::evaluate(double t, const double* x, double* f, double* g) const {
  for (Slot& slot : slots_) {
    if (slot.busy.exchange(true, std::memory_order_acquire))
      continue;
    // This thread owns the slot until the guard releases it.
    struct Release {
      std::atomic<bool>& flag;
      ~Release() { flag.store(false, std::memory_order_release); }
    } release{slot.busy};
    if (!slot.evaluator)
      slot.evaluator = std::make_unique<Evaluator>(*this);
    slot.evaluator->evaluate(t, x, f, g);
    return;
  }
  Evaluator own(*this);  // more concurrent callers than slots
  own.evaluate(t, x, f, g);
}

void EquationPlant::drift(double t, const double* x, double* f) const {
  evaluate(t, x, f, nullptr);
}

void EquationPlant::input_gain(double t, const double* x, double* g) const {
  evaluate(t, x, nullptr, g);
}

void EquationPlant::derivative(const double* x, const PlantInput& in, double* dx) const {
  const int p = output_count(), m = input_dimension();
  double f[16], g[64];  // sizes bounded in checked_degrees()
  evaluate(in.t, x, f, g);
  int offset = 0;
  for (int i = 0; i < p; ++i) {
    const int r = relative_degrees()[static_cast<std::size_t>(i)];
    for (int k = 0; k + 1 < r; ++k)
      dx[offset + k] = x[offset + k + 1];
    double top = f[i] + (in.d ? in.d[i] : 0.0);
    for (int j = 0; j < m; ++j)
      top += g[i * m + j] * in.u[j];
    dx[offset + r - 1] = top;
    offset += r;
  }
}

}  // namespace afc::design

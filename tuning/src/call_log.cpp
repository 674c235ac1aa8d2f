#include "call_log.hpp"

#include <cstring>
#include <stdexcept>

#include "afc/io/input_error.hpp"

namespace afc::tuning::detail {
namespace {

using Clock = std::chrono::steady_clock;

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::string described(const std::string& kind) {
  return kind.empty() ? std::string("cost") : kind;
}

}  // namespace

CallLog::CallLog(const CheckpointOptions& options, const CheckpointHeader& header)
    : path_(options.path), live_since_(Clock::now()) {
  if (path_.empty())
    return;
  if (options.resume) {
    CheckpointLog logged = read_checkpoint(path_);
    const std::string why = checkpoint_mismatch(logged.header, header);
    if (!why.empty())
      throw io::InputError(path_, "checkpoint", why);
    writer_.emplace(CheckpointWriter::resume(path_, logged));
    replay_ = std::move(logged.entries);
  } else {
    writer_.emplace(CheckpointWriter::create(path_, header));
  }
}

const CheckpointEntry* CallLog::next_logged(const std::string& kind,
                                            const std::vector<double>& values) {
  if (next_ >= replay_.size())
    return nullptr;
  const CheckpointEntry& logged = replay_[next_];
  if (logged.kind != kind || !same_bits(logged.values, values)) {
    throw io::InputError(path_, "checkpoint",
                         "the search diverges from the log at entry " +
                             std::to_string(logged.evaluation) + " (the back end asks for the " +
                             described(kind) + " at another point than the logged " +
                             described(logged.kind) + ")");
  }
  ++next_;
  if (next_ == replay_.size()) {  // live from here: time adds to the logged time
    elapsed_before_ = logged.elapsed_seconds;
    live_since_ = Clock::now();
  }
  return &logged;
}

void CallLog::append(CheckpointEntry entry) {
  if (!writer_)
    return;
  entry.evaluation = static_cast<int>(next_) + 1;
  entry.elapsed_seconds = elapsed_seconds();
  writer_->append(entry);
  ++next_;
}

double CallLog::cost(const std::vector<double>& values, const std::function<double()>& live) {
  if (const CheckpointEntry* logged = next_logged("", values)) {
    ++replayed_costs_;
    return logged->cost;
  }
  const double c = live();
  CheckpointEntry e;
  e.values = values;
  e.cost = c;
  append(std::move(e));
  return c;
}

std::vector<double> CallLog::outputs(const std::string& kind, const std::vector<double>& values,
                                     const std::function<std::vector<double>()>& live) {
  if (const CheckpointEntry* logged = next_logged(kind, values))
    return logged->outputs;
  std::vector<double> out = live();
  CheckpointEntry e;
  e.values = values;
  e.kind = kind;
  e.outputs = out;
  append(std::move(e));
  return out;
}

double CallLog::elapsed_seconds() const {
  if (next_ < replay_.size())  // still replaying: the logged time
    return next_ == 0 ? 0.0 : replay_[next_ - 1].elapsed_seconds;
  return elapsed_before_ + std::chrono::duration<double>(Clock::now() - live_since_).count();
}

void CallLog::check_log_used_up() const {
  if (next_ < replay_.size()) {
    throw io::InputError(path_, "checkpoint",
                         "the search diverges from the log at entry " + std::to_string(next_ + 1) +
                             " (it ended after " + std::to_string(next_) +
                             " calls, the log holds " + std::to_string(replay_.size()) + ")");
  }
}

void validate_box_and_start(const std::vector<TunableParameter>& parameters,
                            const std::vector<double>& initial) {
  if (parameters.empty())
    throw std::invalid_argument("parameters: nothing to tune");
  for (const auto& p : parameters) {
    const std::string why = p.validate();
    if (!why.empty())
      throw std::invalid_argument("parameters." + p.name + ": " + why);
  }
  if (initial.size() != parameters.size()) {
    throw std::invalid_argument("initial: " + std::to_string(initial.size()) + " values for " +
                                std::to_string(parameters.size()) + " parameters");
  }
  for (std::size_t i = 0; i < initial.size(); ++i) {
    const TunableParameter& p = parameters[i];
    if (!(initial[i] >= p.lower && initial[i] <= p.upper)) {
      throw std::invalid_argument("initial." + p.name + ": " + std::to_string(initial[i]) +
                                  " is outside [" + std::to_string(p.lower) + ", " +
                                  std::to_string(p.upper) + "]");
    }
  }
}

std::string setting(const std::string& name, double value) {
  return name + " " + exact_number(value);
}
std::string setting(const std::string& name, int value) {
  return name + " " + std::to_string(value);
}

}  // namespace afc::tuning::detail

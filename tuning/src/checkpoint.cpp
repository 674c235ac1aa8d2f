#include "afc/tuning/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"

namespace afc::tuning {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw io::InputError(path, "checkpoint", reason);
}

std::string system_reason(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

std::string quoted(const std::string& text) {
  return nlohmann::json(text).dump();
}

// A number as a JSON token: exact_number, or a string for the values JSON has no number for.
std::string logged_number(double value) {
  if (std::isnan(value))
    return "\"nan\"";
  if (std::isinf(value))
    return value > 0 ? "\"inf\"" : "\"-inf\"";
  return exact_number(value);
}

std::string numbers(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i)
    out += (i ? "," : "") + logged_number(values[i]);
  return out + "]";
}

const char* scale_name(Scale scale) {
  return scale == Scale::kLog ? "log" : "linear";
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i], b[i]))
      return false;
  }
  return true;
}

// Strict readers of one line's JSON: each failure names the line and the key.
class LineReader {
 public:
  LineReader(const std::string& path, std::size_t line, const std::string& text)
      : path_(path), line_(line) {
    try {
      json_ = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error&) {
      fail_here("not valid JSON");
    }
    if (!json_.is_object())
      fail_here("not a JSON object");
  }

  const nlohmann::json& member(const char* key) const {
    const auto it = json_.find(key);
    if (it == json_.end())
      fail_here(std::string("'") + key + "' missing");
    return *it;
  }
  double number(const nlohmann::json& value, const char* key) const {
    if (value.is_string()) {  // logged_number's non-finite values
      const std::string text = value.get<std::string>();
      if (text == "nan")
        return std::numeric_limits<double>::quiet_NaN();
      if (text == "inf" || text == "-inf")
        return text == "inf" ? std::numeric_limits<double>::infinity()
                             : -std::numeric_limits<double>::infinity();
    }
    if (!value.is_number())
      fail_here(std::string("'") + key + "' is not a number");
    return value.get<double>();
  }
  double number(const char* key) const { return number(member(key), key); }
  long long integer(const char* key) const {
    const nlohmann::json& value = member(key);
    if (!value.is_number_integer())
      fail_here(std::string("'") + key + "' is not an integer");
    return value.get<long long>();
  }
  std::string string(const nlohmann::json& value, const char* key) const {
    if (!value.is_string())
      fail_here(std::string("'") + key + "' is not a string");
    return value.get<std::string>();
  }
  std::string string(const char* key) const { return string(member(key), key); }
  std::vector<double> numbers(const char* key) const {
    const nlohmann::json& value = member(key);
    if (!value.is_array())
      fail_here(std::string("'") + key + "' is not an array");
    std::vector<double> out;
    for (const auto& v : value)
      out.push_back(number(v, key));
    return out;
  }
  bool has(const char* key) const { return json_.contains(key); }

  [[noreturn]] void fail_here(const std::string& reason) const {
    fail(path_, "line " + std::to_string(line_) + ": " + reason);
  }

 private:
  const std::string& path_;
  std::size_t line_;
  nlohmann::json json_;
};

CheckpointHeader read_header(const LineReader& r) {
  if (r.string("format") != kCheckpointFormat)
    r.fail_here(std::string("not a checkpoint log (format is not \"") + kCheckpointFormat + "\")");
  if (r.integer("version") != kCheckpointVersion) {
    r.fail_here("version " + std::to_string(r.integer("version")) + " is not supported (only " +
                std::to_string(kCheckpointVersion) + ")");
  }
  CheckpointHeader h;
  h.source_sha256 = r.string("config_sha256");
  h.algorithm = r.string("optimiser");
  const long long seed = r.integer("seed");
  const long long budget = r.integer("max_evaluations");
  if (seed < 0 || budget < 1 || budget > 1000000000)
    r.fail_here("seed or max_evaluations out of range");
  h.seed = static_cast<unsigned>(seed);
  h.max_evaluations = static_cast<int>(budget);
  h.relative_tolerance = r.number("relative_tolerance");
  h.initial_step = r.number("initial_step");
  const nlohmann::json& params = r.member("parameters");
  if (!params.is_array())
    r.fail_here("'parameters' is not an array");
  for (const auto& p : params) {
    if (!p.is_object() || !p.contains("name") || !p.contains("min") || !p.contains("max") ||
        !p.contains("scale") || !p.contains("start")) {
      r.fail_here("a parameter needs name, min, max, scale and start");
    }
    TunableParameter t;
    t.name = r.string(p["name"], "name");
    t.lower = r.number(p["min"], "min");
    t.upper = r.number(p["max"], "max");
    const std::string scale = r.string(p["scale"], "scale");
    if (scale != "linear" && scale != "log")
      r.fail_here("scale '" + scale + "' is neither linear nor log");
    t.scale = scale == "log" ? Scale::kLog : Scale::kLinear;
    h.parameters.push_back(t);
    h.initial.push_back(r.number(p["start"], "start"));
  }
  if (r.has("settings"))
    h.settings = r.string("settings");
  return h;
}

CheckpointEntry read_entry(const LineReader& r, std::size_t parameter_count) {
  CheckpointEntry e;
  const long long index = r.integer("evaluation");
  if (index < 1 || index > 1000000000)
    r.fail_here("evaluation index out of range");
  e.evaluation = static_cast<int>(index);
  e.values = r.numbers("values");
  if (e.values.size() != parameter_count) {
    r.fail_here(std::to_string(e.values.size()) + " values for " + std::to_string(parameter_count) +
                " parameters");
  }
  if (r.has("kind")) {
    e.kind = r.string("kind");
    if (e.kind.empty())
      r.fail_here("'kind' is empty");
    e.outputs = r.numbers("outputs");
  } else {
    e.cost = r.number("cost");
  }
  e.elapsed_seconds = r.number("elapsed");
  return e;
}

}  // namespace

std::string exact_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  std::string text = buffer;
  // "-0" would read back as the integer 0, i.e. +0.0: keep it a floating-point token.
  if (std::isfinite(value) && text.find_first_of(".eE") == std::string::npos)
    text += ".0";
  return text;
}

std::string checkpoint_header_line(const CheckpointHeader& h) {
  std::ostringstream out;
  out << "{\"format\":" << quoted(kCheckpointFormat) << ",\"version\":" << kCheckpointVersion
      << ",\"config_sha256\":" << quoted(h.source_sha256)
      << ",\"optimiser\":" << quoted(h.algorithm) << ",\"seed\":" << h.seed
      << ",\"max_evaluations\":" << h.max_evaluations
      << ",\"relative_tolerance\":" << exact_number(h.relative_tolerance)
      << ",\"initial_step\":" << exact_number(h.initial_step) << ",\"parameters\":[";
  for (std::size_t i = 0; i < h.parameters.size(); ++i) {
    const TunableParameter& p = h.parameters[i];
    out << (i ? "," : "") << "{\"name\":" << quoted(p.name) << ",\"min\":" << exact_number(p.lower)
        << ",\"max\":" << exact_number(p.upper) << ",\"scale\":" << quoted(scale_name(p.scale))
        << ",\"start\":" << exact_number(i < h.initial.size() ? h.initial[i] : 0.0) << "}";
  }
  out << "]";
  if (!h.settings.empty())
    out << ",\"settings\":" << quoted(h.settings);
  out << "}\n";
  return out.str();
}

std::string checkpoint_entry_line(const CheckpointEntry& e) {
  const std::string answer =
      e.kind.empty() ? ",\"cost\":" + logged_number(e.cost)
                     : ",\"kind\":" + quoted(e.kind) + ",\"outputs\":" + numbers(e.outputs);
  return "{\"evaluation\":" + std::to_string(e.evaluation) + ",\"values\":" + numbers(e.values) +
         answer + ",\"elapsed\":" + exact_number(e.elapsed_seconds) + "}\n";
}

CheckpointLog read_checkpoint(const std::string& path) {
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const io::InputError& e) {
    fail(path, e.reason() + (std::filesystem::exists(path)
                                 ? std::string()
                                 : " (no log to resume: run without --resume first)"));
  }
  CheckpointLog log;
  std::size_t begin = 0, line = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      // Killed in the middle of a write: the candidate is simply evaluated again.
      if (line == 0)
        fail(path, "line 1: the header is incomplete");
      log.partial_last_line = true;
      break;
    }
    ++line;
    const LineReader reader(path, line, text.substr(begin, end - begin));
    if (line == 1) {
      log.header = read_header(reader);
    } else {
      CheckpointEntry e = read_entry(reader, log.header.parameters.size());
      if (e.evaluation != static_cast<int>(log.entries.size()) + 1) {
        reader.fail_here("evaluation " + std::to_string(e.evaluation) + " follows evaluation " +
                         std::to_string(log.entries.size()));
      }
      log.entries.push_back(std::move(e));
    }
    begin = end + 1;
    log.complete_bytes = begin;
  }
  if (line == 0)
    fail(path, "empty (no header)");
  return log;
}

std::string checkpoint_mismatch(const CheckpointHeader& logged, const CheckpointHeader& expected) {
  if (logged.source_sha256 != expected.source_sha256) {
    return "written for a different config (sha256 " + logged.source_sha256 + ", this config has " +
           expected.source_sha256 + ")";
  }
  if (logged.algorithm != expected.algorithm)
    return "written for optimiser " + logged.algorithm + ", not " + expected.algorithm;
  if (logged.seed != expected.seed) {
    return "written with seed " + std::to_string(logged.seed) + ", not " +
           std::to_string(expected.seed);
  }
  if (logged.max_evaluations != expected.max_evaluations) {
    return "written for " + std::to_string(logged.max_evaluations) + " evaluations, not " +
           std::to_string(expected.max_evaluations);
  }
  if (!same_bits(logged.relative_tolerance, expected.relative_tolerance) ||
      !same_bits(logged.initial_step, expected.initial_step)) {
    return "written with another relative tolerance or initial step";
  }
  if (logged.parameters.size() != expected.parameters.size()) {
    return "written for " + std::to_string(logged.parameters.size()) + " parameters, not " +
           std::to_string(expected.parameters.size());
  }
  for (std::size_t i = 0; i < logged.parameters.size(); ++i) {
    const TunableParameter &a = logged.parameters[i], &b = expected.parameters[i];
    if (a.name != b.name) {
      return "parameter " + std::to_string(i + 1) + " is '" + a.name + "' in the log, '" + b.name +
             "' here";
    }
    if (!same_bits(a.lower, b.lower) || !same_bits(a.upper, b.upper) || a.scale != b.scale) {
      return "parameter " + a.name + ": bounds [" + exact_number(a.lower) + ", " +
             exact_number(a.upper) + "] " + scale_name(a.scale) + " in the log, [" +
             exact_number(b.lower) + ", " + exact_number(b.upper) + "] " + scale_name(b.scale) +
             " here";
    }
  }
  if (!same_bits(logged.initial, expected.initial))
    return "written for another starting point";
  if (logged.settings != expected.settings)
    return "written with other settings (" + logged.settings + ", not " + expected.settings + ")";
  return {};
}

CheckpointWriter CheckpointWriter::create(const std::string& path, const CheckpointHeader& header) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty())
    std::filesystem::create_directories(parent, error);
  if (error)
    fail(path, "cannot create the directory: " + error.message());
  try {
    io::write_file_atomically(path, checkpoint_header_line(header));
  } catch (const io::InputError& e) {
    fail(path, e.reason());
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0)
    fail(path, system_reason("cannot open for appending"));
  return CheckpointWriter(path, fd);
}

CheckpointWriter CheckpointWriter::resume(const std::string& path, const CheckpointLog& log) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0)
    fail(path, system_reason("cannot open for appending"));
  CheckpointWriter writer(path, fd);
  // Appending after a partial line would glue the next entry to it: cut it off first.
  if (log.partial_last_line &&
      (::ftruncate(fd, static_cast<off_t>(log.complete_bytes)) != 0 || ::fsync(fd) != 0)) {
    fail(path, system_reason("cannot cut off the partial last line"));
  }
  return writer;
}

CheckpointWriter::CheckpointWriter(CheckpointWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

CheckpointWriter& CheckpointWriter::operator=(CheckpointWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0)
      ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_ >= 0)
    ::close(fd_);
}

void CheckpointWriter::append(const CheckpointEntry& entry) {
  const std::string line = checkpoint_entry_line(entry);
  // One write(2) for the whole line; the loop only matters if the kernel writes it in parts
  // (a regular file normally takes it at once), and O_APPEND keeps the parts together.
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      fail(path_, system_reason("cannot append"));
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0)
    fail(path_, system_reason("cannot flush"));
}

}  // namespace afc::tuning

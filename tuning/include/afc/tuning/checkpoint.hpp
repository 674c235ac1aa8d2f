// The checkpoint log of a bounded search: an append-only JSON-lines file from which an interrupted
// search is resumed exactly (docs/reliability.md, "Crash-safe tuning").
//
// Line 1 is the header: what the search is (format, version, the sha256 of the source config, the
// parameters with their bounds and starting values, the optimiser and its settings). Every further
// line is one evaluation: its index, the candidate's physical values, the cost the optimiser was
// given and the elapsed wall time, numbers with 17 significant digits (they read back to the same
// double; a non-finite one is the string "nan", "inf" or "-inf"). The gradient-based back ends
// (minimize_ipopt, minimize_least_squares) also log what else they ask for, each call a line with
// a `kind` ("gradient", "residuals", "constraint N", "constraint_gradient N") and its `outputs`,
// and describe their settings in the header's `settings` text. Each line is written with one
// write(2) and fsync'ed before the optimiser continues, so that a kill at any moment leaves at most
// a partial last line, which a reader ignores.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

inline constexpr const char* kCheckpointFormat = "afc-tuning-checkpoint";
inline constexpr int kCheckpointVersion = 1;

/// What a log was written for. A resumed search must match it field for field.
struct CheckpointHeader {
  std::string source_sha256;  ///< of the config text (empty when the caller has none)
  std::string algorithm;
  unsigned seed = 1;
  int max_evaluations = 0;
  double relative_tolerance = 0.0;
  double initial_step = 0.0;
  std::vector<TunableParameter> parameters;
  std::vector<double> initial;  ///< the starting point, physical values
  /// The back end's further settings as text (empty for minimize_bounded); must match on resume.
  std::string settings = {};
};

struct CheckpointEntry {
  int evaluation = 0;  ///< 1-based, consecutive
  std::vector<double> values;
  double cost = 0.0;             ///< as given to the optimiser (a non-finite cost already replaced)
  double elapsed_seconds = 0.0;  ///< wall time of the search up to this evaluation, all sessions
  /// Empty: a cost evaluation (`cost`). Otherwise what was called, e.g. "gradient", with its
  /// result in `outputs` (`cost` unused).
  std::string kind = {};
  std::vector<double> outputs = {};
};

struct CheckpointLog {
  CheckpointHeader header;
  std::vector<CheckpointEntry> entries;
  std::size_t complete_bytes = 0;  ///< length of the header and the complete entry lines
  bool partial_last_line = false;  ///< a last line without its newline was ignored
};

/// The header line and an entry line, each ending in '\n'.
std::string checkpoint_header_line(const CheckpointHeader& header);
std::string checkpoint_entry_line(const CheckpointEntry& entry);

/// Reads a log. A partial last line (no newline: the writer was killed mid-write) is ignored.
/// Throws io::InputError(path, "checkpoint", reason) when the file cannot be read, the header is
/// not a checkpoint header, or a complete line is not a valid entry (or not the next index).
CheckpointLog read_checkpoint(const std::string& path);

/// Empty when `logged` describes the same search as `expected`, else the first difference
/// (e.g. "written for a different config (sha256 ...)").
std::string checkpoint_mismatch(const CheckpointHeader& logged, const CheckpointHeader& expected);

/// Appends entries to a log, one write(2) and one fsync(2) per entry. Move-only; closes on
/// destruction.
class CheckpointWriter {
 public:
  /// Starts a new log at `path` (replacing any old one): the header is written to a temporary
  /// file beside it and renamed into place, so the log exists only with a complete header. The
  /// parent directory is created if missing. Throws io::InputError naming the path.
  static CheckpointWriter create(const std::string& path, const CheckpointHeader& header);
  /// Continues the log `path` read as `log`: a partial last line is cut off, then entries are
  /// appended after the complete ones.
  static CheckpointWriter resume(const std::string& path, const CheckpointLog& log);

  CheckpointWriter(CheckpointWriter&& other) noexcept;
  CheckpointWriter& operator=(CheckpointWriter&& other) noexcept;
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  ~CheckpointWriter();

  /// Writes the entry's line and makes it durable before returning. Throws io::InputError.
  void append(const CheckpointEntry& entry);
  const std::string& path() const { return path_; }

 private:
  CheckpointWriter(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

/// The number as written in a log: 17 significant digits, which read back to the same double.
std::string exact_number(double value);

}  // namespace afc::tuning

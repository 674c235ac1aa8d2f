// Scratch files for the checkpoint tests (checkpoint_test.cpp, backend_checkpoint_test.cpp): a
// directory removed at the end of the test, whole-file reads and writes, a log cut after a number
// of entries, and bitwise comparison of doubles.
#pragma once

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace afc::tuning::test {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("afc-checkpoint-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// The header and the first `entries` complete lines of a log.
inline std::string first_lines(const std::string& text, int entries) {
  std::size_t at = 0;
  for (int line = 0; line <= entries; ++line)
    at = text.find('\n', at) + 1;
  return text.substr(0, at);
}

inline bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace afc::tuning::test

// Crash-safe file output: a reader sees either the old file or the complete new one.
#pragma once

#include <string>

namespace afc::io {

/// Writes `contents` to a temporary file beside `path`, flushes it to disk, then renames it over
/// `path`. Throws InputError naming the path when any step fails (and removes the temporary).
void write_file_atomically(const std::string& path, const std::string& contents);

/// Reads a whole file; throws InputError naming the path when it cannot.
std::string read_file(const std::string& path);

}  // namespace afc::io

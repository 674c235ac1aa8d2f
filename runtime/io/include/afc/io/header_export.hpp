// Export of a frozen controller as a C++ header: no parser and no file system on the target.
#pragma once

#include <string>

#include "afc/io/frozen_file.hpp"

namespace afc::io {

/// A self-contained header that defines `inline afc::runtime::GpRobustFnnParams NAME()` returning
/// exactly the parameters of `file` (every double printed with 17 significant digits, which
/// round-trips), plus the checksum of the source file as a string constant. It depends only on
/// the header-only runtime. `name` must be a C++ identifier.
std::string export_cpp_header(const FrozenFile& file, const std::string& name);

}  // namespace afc::io

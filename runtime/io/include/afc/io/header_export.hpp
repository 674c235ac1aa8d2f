// Export of a frozen controller as a C++ header: no parser and no file system on the target.
#pragma once

#include <string>

#include "afc/io/frozen_file.hpp"

namespace afc::io {

/// A self-contained header that defines `inline afc::runtime::<Scheme>Params NAME()` (e.g.
/// GpRobustFnnParams, HInfinityTrackingParams: whichever scheme `file` holds) returning exactly
/// the parameters of `file`, built with plain C++ initialisers and every double printed with 17
/// significant digits (which round-trips), plus the checksum of the source file as the string
/// constant `NAME_checksum`. It includes only <limits> and the scheme's runtime header, so it
/// compiles with nothing but Eigen and runtime/include. `name` must be a C++ identifier (else
/// std::invalid_argument); throws InputError when the file's scheme, parameters and certificate
/// disagree (as to_json).
std::string export_cpp_header(const FrozenFile& file, const std::string& name);

}  // namespace afc::io

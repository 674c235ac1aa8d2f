// SHA-256 (FIPS 180-4), for the checksum of frozen files.
#pragma once

#include <string>
#include <string_view>

namespace afc::io {

/// Lower-case hex SHA-256 digest of `bytes`.
std::string sha256_hex(std::string_view bytes);

}  // namespace afc::io

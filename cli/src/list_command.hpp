// afc list: what this afc knows — schemes, plants, optimisers (with their parameters), the seed
// tuning examples and the reproductions.
#pragma once

#include <string>

namespace afc::cli {

/// The text `afc list` prints.
std::string list_everything();

}  // namespace afc::cli

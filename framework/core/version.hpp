#pragma once

#include <string>

namespace pois {

// "pois 0.1.0 (sdk abi 1)"
std::string version_text();

}  // namespace pois

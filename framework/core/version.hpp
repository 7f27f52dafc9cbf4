#pragma once

#include <string>

namespace pois {

// What --version prints: "pois <version> (sdk abi <POIS_SDK_ABI>, <abi_tag()>)"; a plugin
// loads only if its ABI tag equals the one shown.
std::string version_text();

}  // namespace pois

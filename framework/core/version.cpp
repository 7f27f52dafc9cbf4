#include "core/version.hpp"

#include "pois/version.hpp"

namespace pois {

std::string version_text() {
  return "pois " POIS_VERSION_STRING " (sdk abi " POIS_STRINGIFY(POIS_SDK_ABI) ", " + abi_tag() + ")";
}

}  // namespace pois

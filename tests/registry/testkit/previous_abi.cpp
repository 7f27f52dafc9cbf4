// A plugin built against the previous SDK (before a kind was added, say): its ABI tag
// agrees with the host's in every field but `sdk`.
#include <string>
#include <vector>

#include <boost/dll/alias.hpp>

#include "pois/version.hpp"

namespace {
const char* previous_sdk_tag() {
  static const std::string tag = [] {
    const std::string host = pois::abi_tag(), current = "sdk=" POIS_STRINGIFY(POIS_SDK_ABI);
    return "sdk=" + std::to_string(POIS_SDK_ABI - 1) + host.substr(current.size());
  }();
  return tag.c_str();
}
}  // namespace

BOOST_DLL_ALIAS(previous_sdk_tag, pois_abi_tag)

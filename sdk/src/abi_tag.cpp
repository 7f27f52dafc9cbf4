// Compiled into every plugin by pois_add_plugin(): the library's ABI tag, which the host
// reads and compares with its own before calling any factory.
#include <string>
#include <vector>

#include <boost/dll/alias.hpp>

#include "pois/version.hpp"

namespace {
const char* pois_abi_tag_text() {
  static const std::string tag = pois::abi_tag();
  return tag.c_str();
}
}  // namespace

BOOST_DLL_ALIAS(pois_abi_tag_text, pois_abi_tag)

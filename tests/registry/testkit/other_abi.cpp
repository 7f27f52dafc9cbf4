// A plugin built against another SDK: its ABI tag (POIS_TEST_ABI_TAG) differs from the host's.
#include <vector>

#include <boost/dll/alias.hpp>

#ifndef POIS_TEST_ABI_TAG
#define POIS_TEST_ABI_TAG \
  "sdk=999;compiler=gcc-1;libstdc++=1;cxx11-abi=0;eigen=3.4;eigen-align=16/16;eigen-index=8"
#endif

namespace {
const char* other_tag() {
  return POIS_TEST_ABI_TAG;
}
}  // namespace

BOOST_DLL_ALIAS(other_tag, pois_abi_tag)

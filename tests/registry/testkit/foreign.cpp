// A shared library that is not a pois plugin: it exports a function but no ABI tag.
#include <boost/config.hpp>

extern "C" BOOST_SYMBOL_EXPORT int foreign_function() {
  return 42;
}

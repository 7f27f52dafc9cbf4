// Several strings as one message between ranks: each field as "<length>:<bytes>".
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace pois {

inline std::string pack_fields(const std::vector<std::string>& fields) {
  std::string out;
  for (const auto& f : fields) out += std::to_string(f.size()) + ":" + f;
  return out;
}

// Throws std::runtime_error for bytes pack_fields() did not write.
inline std::vector<std::string> unpack_fields(const std::string& bytes) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t colon = bytes.find(':', at);
    if (colon == std::string::npos || colon == at)
      throw std::runtime_error("a damaged message between ranks");
    const std::size_t n = std::stoull(bytes.substr(at, colon - at));
    if (colon + 1 + n > bytes.size()) throw std::runtime_error("a damaged message between ranks");
    out.push_back(bytes.substr(colon + 1, n));
    at = colon + 1 + n;
  }
  return out;
}

}  // namespace pois

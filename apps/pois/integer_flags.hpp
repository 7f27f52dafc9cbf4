// Integer flags checked on their text. CLI11 2.1 converts an out-of-range integer to the
// type's limit and a negative one into an unsigned flag by wrapping it, without a word
// (--seeds 99999999999999999999 became 2^63 - 1, --seed -1 became 2^64 - 1).
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <limits>
#include <string>
#include <system_error>

namespace pois::app {

template <class T>
CLI::Validator integer_flag() {
  return CLI::Validator(
      [](std::string& text) {
        T value{};
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (!text.empty() && error == std::errc() && stop == end) return std::string();
        return "must be an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
               std::to_string(std::numeric_limits<T>::max()) + "], got " + text;
      },
      "INTEGER");
}

}  // namespace pois::app

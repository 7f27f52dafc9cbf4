// Counts in messages: "1 figure", "2 figures", "0 figures". One helper, so that every printed
// count agrees with its number (issue 27: "1 figures").
#pragma once

#include <concepts>
#include <string>
#include <string_view>

namespace pois {

// `n` and the noun, singular for exactly 1 and plural otherwise (0 and negative counts
// included). The plural is the noun plus "s" unless `plural` says otherwise ("series").
template <std::integral N>
std::string count(N n, std::string_view noun, std::string_view plural = {}) {
  std::string text = std::to_string(n);
  text += ' ';
  if (n == 1)
    text += noun;
  else if (!plural.empty())
    text += plural;
  else
    (text += noun) += 's';
  return text;
}

}  // namespace pois

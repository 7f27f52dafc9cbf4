// Mutants of a manifest file, as a careful tester makes them by hand: values replaced
// by hostile ones (huge, negative, tiny, inf, nan, other types), keys deleted,
// duplicated and invented, values swapped, tables renamed, the file truncated, and the
// same hostile values given as --set overrides. Deterministic: mutant k of a file is
// drawn from pois::Rng::derive(seed, file index, k).
#pragma once

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <pois/rng.hpp>

namespace pois::fuzz {

struct Mutant {
  std::string text;                    // the manifest file's text
  std::vector<std::string> overrides;  // "path=value", given as --set
  std::string description;             // what was done, for failure messages
  bool non_finite = false;             // sets inf or nan somewhere: must be refused
};

// A "key = value" line of the manifest, inside table `table`.
struct KeyLine {
  std::size_t line = 0;  // 0-based index into the lines
  std::string table, key, value;
};

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      if (start < text.size()) lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

inline std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// Table headers and single-line "key = value" pairs (the shipped manifests' style).
inline std::vector<KeyLine> key_lines(const std::vector<std::string>& lines) {
  std::vector<KeyLine> out;
  std::string table;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string l = trimmed(lines[i]);
    if (l.empty() || l[0] == '#') continue;
    if (l[0] == '[') {
      table = l.substr(1, l.find(']') - 1);
      continue;
    }
    const std::size_t eq = l.find('=');
    if (eq == std::string::npos) continue;
    out.push_back({i, table, trimmed(l.substr(0, eq)), trimmed(l.substr(eq + 1))});
  }
  return out;
}

inline std::vector<std::size_t> header_lines(const std::vector<std::string>& lines) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (trimmed(lines[i]).rfind("[", 0) == 0) out.push_back(i);
  return out;
}

// Values no parameter should take silently, with whether each is inf or nan somewhere.
struct Hostile {
  const char* text;
  bool non_finite;
};
inline const std::vector<Hostile>& hostile_values() {
  static const std::vector<Hostile> values = {
      {"inf", true},
      {"-inf", true},
      {"nan", true},
      {"+inf", true},
      {"[inf]", true},
      {"[1.0, nan]", true},
      {"1e308", false},
      {"-1e308", false},
      {"1.7976931348623157e308", false},
      {"1e-320", false},
      {"-1e-320", false},
      {"0", false},
      {"0.0", false},
      {"-1", false},
      {"-0.5", false},
      {"9223372036854775807", false},
      {"-9223372036854775808", false},
      {"1000000000", false},
      {"1e9", false},
      {"4294967296", false},
      {"2147483648", false},
      {"\"text\"", false},
      {"\"\"", false},
      {"true", false},
      {"false", false},
      {"[]", false},
      {"[1e9]", false},
      {"[1000000000]", false},
      {"[0]", false},
      {"[-1.0]", false},
      {"[\"a\"]", false},
      {"{}", false},
      {"{ x = 1 }", false},
      {"1979-05-27", false},
  };
  return values;
}

class MutantMaker {
 public:
  MutantMaker(std::string original, std::uint64_t seed, std::uint64_t file_index)
      : original_(std::move(original)),
        lines_(split_lines(original_)),
        keys_(key_lines(lines_)),
        headers_(header_lines(lines_)),
        seed_(seed),
        file_(file_index) {}

  Mutant make(std::uint64_t k) const {
    Rng rng = Rng::derive(seed_, file_, k, Rng::initialization);
    auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.next() % n); };
    const auto& hostile = hostile_values();
    Mutant m;
    m.text = original_;
    std::vector<std::string> lines = lines_;
    switch (pick(11)) {
      case 0:
      case 1: {  // a value in the file replaced
        const KeyLine& kl = keys_[pick(keys_.size())];
        const Hostile& h = hostile[pick(hostile.size())];
        lines[kl.line] = kl.key + " = " + h.text;
        m.non_finite = h.non_finite;
        m.description = "file: [" + kl.table + "] " + kl.key + " = " + h.text;
        break;
      }
      case 2:
      case 3: {  // the same through --set, on an existing key or an invented one
        const Hostile& h = hostile[pick(hostile.size())];
        std::string path;
        if (pick(4) == 0) {
          static const char* invented[] = {
              "run.nonsense", "algorithm.nonsense", "policy.nonsense", "extra.key",
              "run",          "environment.plugin", "step.component",  "plugins.paths"};
          path = invented[pick(sizeof invented / sizeof *invented)];
        } else {
          const KeyLine& kl = keys_[pick(keys_.size())];
          path = (kl.table.empty() ? "" : kl.table + ".") + kl.key;
        }
        m.overrides.push_back(path + "=" + h.text);
        m.non_finite = h.non_finite;
        m.description = "--set " + m.overrides.back();
        break;
      }
      case 4: {  // a key deleted
        const KeyLine& kl = keys_[pick(keys_.size())];
        lines.erase(lines.begin() + static_cast<long>(kl.line));
        m.description = "deleted [" + kl.table + "] " + kl.key;
        break;
      }
      case 5: {  // a key duplicated (a TOML error) or a table header duplicated
        if (pick(2) == 0 || headers_.empty()) {
          const KeyLine& kl = keys_[pick(keys_.size())];
          lines.insert(lines.begin() + static_cast<long>(kl.line) + 1, lines[kl.line]);
          m.description = "duplicated [" + kl.table + "] " + kl.key;
        } else {
          const std::size_t h = headers_[pick(headers_.size())];
          lines.push_back(lines[h]);
          m.description = "duplicated header " + lines[h];
        }
        break;
      }
      case 6: {  // two values swapped
        const KeyLine& a = keys_[pick(keys_.size())];
        const KeyLine& b = keys_[pick(keys_.size())];
        lines[a.line] = a.key + " = " + b.value;
        lines[b.line] = b.key + " = " + a.value;
        m.description = "swapped [" + a.table + "] " + a.key + " and [" + b.table + "] " + b.key;
        break;
      }
      case 7: {  // the type of a value changed
        const KeyLine& kl = keys_[pick(keys_.size())];
        const bool quoted = !kl.value.empty() && kl.value.front() == '"';
        std::string v;
        switch (pick(3)) {
          case 0:
            v = quoted ? kl.value.substr(1, kl.value.size() > 2 ? kl.value.size() - 2 : 0)
                       : "\"" + kl.value + "\"";
            break;
          case 1:
            v = "[" + kl.value + "]";
            break;
          default:
            v = kl.value + kl.value;
            break;
        }
        lines[kl.line] = kl.key + " = " + v;
        m.description = "retyped [" + kl.table + "] " + kl.key + " = " + v;
        break;
      }
      case 8: {  // an invented key, or a table renamed
        if (pick(2) == 0 || headers_.empty()) {
          const KeyLine& kl = keys_[pick(keys_.size())];
          lines.insert(lines.begin() + static_cast<long>(kl.line) + 1, "invented_key = 1");
          m.description = "invented key in [" + kl.table + "]";
        } else {
          const std::size_t h = headers_[pick(headers_.size())];
          m.description = "renamed header " + lines[h];
          lines[h] = "[renamed" + std::to_string(pick(100)) + "]";
        }
        break;
      }
      case 9: {  // a number made a plausible other one (mostly accepted: checks acceptance)
        std::vector<const KeyLine*> numbers;
        for (const auto& kl : keys_)
          if (!kl.value.empty() &&
              (std::isdigit(static_cast<unsigned char>(kl.value[0])) || kl.value[0] == '-'))
            numbers.push_back(&kl);
        if (numbers.empty()) break;
        const KeyLine& kl = *numbers[pick(numbers.size())];
        static const char* factors[] = {"2", "0.5", "3", "0.1"};
        const double v = std::strtod(kl.value.c_str(), nullptr) * std::strtod(factors[pick(4)], nullptr);
        const bool integral = kl.value.find_first_of(".eE") == std::string::npos;
        const std::string text = integral ? std::to_string(static_cast<long long>(v)) : std::to_string(v);
        lines[kl.line] = kl.key + " = " + text;
        m.description = "scaled [" + kl.table + "] " + kl.key + " = " + text;
        break;
      }
      default: {  // truncated
        const std::size_t cut = pick(original_.size() + 1);
        m.text = original_.substr(0, cut);
        m.description = "truncated at byte " + std::to_string(cut);
        return m;
      }
    }
    m.text = join_lines(lines);
    return m;
  }

 private:
  std::string original_;
  std::vector<std::string> lines_;
  std::vector<KeyLine> keys_;
  std::vector<std::size_t> headers_;
  std::uint64_t seed_, file_;
};

}  // namespace pois::fuzz

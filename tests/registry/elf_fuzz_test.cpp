// Single-byte corruptions and truncations of a shipped plugin (issue 16, item 3). Each
// mutant is listed and, where that succeeds, loaded in a child process: none may end by a
// signal; each is either accepted (the corruption was harmless) or refused with a message
// naming the file.
#include <elf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "registry/plugin_library.hpp"

namespace fs = std::filesystem;
using namespace pois;

namespace {

// A part of the file and whether a mutant of it may be loaded. The dynamic loader and
// the plugin's code trust the dynamic segment, relocations, dynamic symbols and code: a
// changed byte there can make correct-looking code jump anywhere, which no check of the
// headers can see. Those mutants are listed (our reader) but not loaded.
struct Region {
  std::string name;
  std::uint64_t offset = 0, size = 0;
  bool load = false;
};

std::vector<Region> regions_of(const std::string& bytes) {
  Elf64_Ehdr h;
  std::memcpy(&h, bytes.data(), sizeof h);
  std::vector<Region> out = {{"ELF header", 0, sizeof h, true},
                             {"program headers", h.e_phoff, std::uint64_t{h.e_phnum} * h.e_phentsize, true},
                             {"section headers", h.e_shoff, std::uint64_t{h.e_shnum} * h.e_shentsize, true}};
  std::vector<Elf64_Shdr> sections(h.e_shnum);
  std::memcpy(sections.data(), bytes.data() + h.e_shoff, sections.size() * sizeof(Elf64_Shdr));
  const char* names = bytes.data() + sections[h.e_shstrndx].sh_offset;
  const std::map<std::string, bool> wanted = {{".shstrtab", true}, {".symtab", true},    {".strtab", true},
                                              {".comment", true},  {".dynsym", false},   {".dynstr", false},
                                              {".dynamic", false}, {".gnu.hash", false}, {".text", false}};
  for (const auto& s : sections) {
    auto it = wanted.find(names + s.sh_name);
    if (it != wanted.end()) out.push_back({it->first, s.sh_offset, s.sh_size, it->second});
  }
  return out;
}

struct Mutant {
  std::string description;
  std::string bytes;
  bool load = false;
};

std::vector<Mutant> mutants_of(const std::string& original) {
  std::vector<Mutant> out;
  std::mt19937_64 rng(16);
  auto set_byte = [&](const Region& r, std::uint64_t at, unsigned char value) {
    Mutant m{r.name + ": byte " + std::to_string(at) + " = " + std::to_string(value), original, r.load};
    m.bytes[at] = static_cast<char>(value);
    out.push_back(std::move(m));
  };
  for (const Region& r : regions_of(original)) {
    if (r.name == "ELF header") {
      for (std::uint64_t at = 0; at < r.size; ++at) {
        set_byte(r, at, 0);
        set_byte(r, at, 0xff);
      }
      continue;
    }
    const int count = r.name == "section headers" ? 120 : r.name == "program headers" ? 40 : 20;
    for (int i = 0; i < count && r.size > 0; ++i) {
      const std::uint64_t at = r.offset + rng() % r.size;
      unsigned char value = static_cast<unsigned char>(rng());
      if (value == static_cast<unsigned char>(original[at])) value ^= 0xff;
      set_byte(r, at, value);
    }
  }
  Elf64_Ehdr h;
  std::memcpy(&h, original.data(), sizeof h);
  std::vector<std::uint64_t> lengths = {0,
                                        1,
                                        4,
                                        5,
                                        20,
                                        63,
                                        64,
                                        100,
                                        h.e_phoff + 56,
                                        h.e_shoff - 1,
                                        h.e_shoff,
                                        h.e_shoff + 64 * 3,
                                        original.size() - 1};
  for (int i = 0; i < 12; ++i) lengths.push_back(rng() % original.size());
  for (std::uint64_t n : lengths)
    out.push_back({"truncated to " + std::to_string(n) + " bytes", original.substr(0, n), true});
  return out;
}

TEST(ElfFuzz, CorruptedAndTruncatedPluginsAreAcceptedOrRefusedNeverACrash) {
  std::ifstream in(POIS_SHIPPED_PLUGIN_FILE, std::ios::binary);
  const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(original.size(), sizeof(Elf64_Ehdr));
  const fs::path dir = fs::temp_directory_path() / ("pois-elf-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  const auto mutants = mutants_of(original);
  ASSERT_GE(mutants.size(), 300u);
  std::size_t refused = 0, accepted = 0;
  for (std::size_t i = 0; i < mutants.size(); ++i) {
    const Mutant& m = mutants[i];
    const fs::path file = dir / ("pois-mutant" + std::to_string(i) + ".so");
    std::ofstream(file, std::ios::binary) << m.bytes;
    const auto outcome = pois::testing::run_in_child([&] {
      try {
        PluginLibrary::list_without_loading(file);
        if (m.load) PluginLibrary::load(file);
      } catch (const std::exception& e) {
        return std::string("refused: ") + e.what();
      }
      return std::string("accepted");
    });
    EXPECT_EQ(outcome.signal, 0) << m.description << ": ended by signal " << outcome.signal;
    if (outcome.output == "accepted") {
      ++accepted;
    } else {
      ++refused;
      EXPECT_EQ(outcome.output.rfind("refused: " + file.string() + ": ", 0), 0u)
          << m.description << ": " << outcome.output;
    }
    fs::remove(file);
  }
  fs::remove_all(dir);
  // The header mutants alone guarantee refusals (the magic number zeroed, say).
  EXPECT_GT(refused, 50u);
  std::printf("%zu mutants: %zu accepted, %zu refused\n", mutants.size(), accepted, refused);
}

}  // namespace

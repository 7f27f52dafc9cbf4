// A plugin file read as ELF without loading it: its headers are checked against the file
// (sizes, offsets, string tables terminated) and its exported symbols listed. Nothing here
// trusts a field before it has been checked, so a damaged file is refused with the reason
// instead of crashing the reader (Boost.DLL 1.74's library_info reads offsets unchecked).
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pois {

// Why a file is not a readable ELF shared library; what() is the reason, without the path.
class ElfFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What `path` is when it is not a regular file ("does not exist", "is a directory", "is a
// FIFO", ...); empty for a regular file. Never opens the file, so a FIFO cannot block.
std::string not_a_regular_file(const std::filesystem::path& path);

class ElfFile {
 public:
  // Opens `path` (never blocking, e.g. on a FIFO) and checks that it is a 64-bit ELF shared
  // library of this machine whose program headers, section headers, string tables and
  // symbol tables all lie inside the file. Throws ElfFileError.
  static ElfFile read(const std::filesystem::path& path);

  // The defined, exported (global or weak, default visibility, non-empty) symbols that lie
  // in the section named `section`, in the order of the full symbol table (of the dynamic
  // one in a stripped file).
  std::vector<std::string> exported_symbols(std::string_view section) const;

 private:
  struct Symbol {
    std::string name;
    std::size_t section;  // index into section_names_
  };
  std::vector<std::string> section_names_;
  std::vector<Symbol> exported_;
};

}  // namespace pois

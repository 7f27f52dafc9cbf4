#include "registry/elf_file.hpp"

#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace pois {

namespace {

#if defined(__x86_64__)
constexpr unsigned host_machine = EM_X86_64;
#elif defined(__aarch64__)
constexpr unsigned host_machine = EM_AARCH64;
#elif defined(__riscv) && __riscv_xlen == 64
constexpr unsigned host_machine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr unsigned host_machine = EM_PPC64;
#elif defined(__s390x__)
constexpr unsigned host_machine = EM_S390;
#else
constexpr unsigned host_machine = EM_NONE;  // unknown here: the loader checks the machine
#endif

#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr unsigned char host_data = ELFDATA2LSB;
#else
constexpr unsigned char host_data = ELFDATA2MSB;
#endif

[[noreturn]] void refuse(const std::string& reason) {
  throw ElfFileError(reason);
}

std::string n(std::uint64_t v) {
  return std::to_string(v);
}

std::string file_type_text(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory, not a library file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

// The open file; every read is checked against its size first.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0)
      refuse(errno == ENOENT ? "does not exist" : std::string("cannot be opened: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) refuse(std::string("cannot be examined: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) refuse(file_type_text(st.st_mode));
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~Reader() { ::close(fd_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  std::uint64_t size() const { return size_; }
  bool contains(std::uint64_t offset, std::uint64_t bytes) const {
    return offset <= size_ && bytes <= size_ - offset;
  }

  // `what` names the part for the message when it does not lie inside the file.
  void read(std::uint64_t offset, std::uint64_t bytes, void* out, const std::string& what) const {
    if (!contains(offset, bytes))
      refuse(what + " (offset " + n(offset) + ", " + n(bytes) + " bytes) runs past the end of the file (" +
             n(size_) + " bytes)");
    auto* p = static_cast<char*>(out);
    while (bytes > 0) {
      const ssize_t got = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0)
        refuse("read error at offset " + n(offset) +
               (got < 0 ? std::string(": ") + std::strerror(errno) : ""));
      p += got;
      offset += static_cast<std::uint64_t>(got);
      bytes -= static_cast<std::uint64_t>(got);
    }
  }
  template <class T>
  std::vector<T> read_array(std::uint64_t offset, std::uint64_t count, const std::string& what) const {
    static_assert(std::is_trivially_copyable_v<T>);
    if (count > size_ / sizeof(T))  // before the multiplication can overflow
      refuse(what + " (" + n(count) + " entries of " + n(sizeof(T)) + " bytes) is larger than the file (" +
             n(size_) + " bytes)");
    std::vector<T> out(count);
    read(offset, count * sizeof(T), out.data(), what);
    return out;
  }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

std::string section_text(std::size_t index) {
  return "section " + n(index);
}

// A string table's bytes, checked to end in NUL so every name read from it terminates.
std::vector<char> read_string_table(const Reader& file, const std::vector<Elf64_Shdr>& sections,
                                    std::size_t index, const std::string& role) {
  const Elf64_Shdr& s = sections[index];
  if (s.sh_type != SHT_STRTAB) refuse(role + " (" + section_text(index) + ") is not a string table");
  if (s.sh_size == 0) refuse(role + " (" + section_text(index) + ") is empty");
  auto bytes = file.read_array<char>(s.sh_offset, s.sh_size, role + " (" + section_text(index) + ")");
  if (bytes.back() != '\0') refuse(role + " (" + section_text(index) + ") does not end in a NUL byte");
  return bytes;
}

// The dynamic loader maps and protects memory as the program headers say without checking
// them against each other: a segment larger than its neighbour's gap, or a RELRO range
// outside the image, overwrites or write-protects foreign memory. What a linker always
// writes is required: loadable segments ascending and disjoint, zero-filled memory only in
// writable ones, every other segment inside one of them at the matching file offset, every
// file range inside the file.
std::vector<Elf64_Phdr> check_program_headers(const Reader& file, const Elf64_Ehdr& h) {
  if (h.e_phnum == 0) refuse("has no program headers (not a loadable library)");
  if (h.e_phentsize != sizeof(Elf64_Phdr))
    refuse("program header entry size is " + n(h.e_phentsize) + ", not " + n(sizeof(Elf64_Phdr)));
  const auto segments = file.read_array<Elf64_Phdr>(h.e_phoff, h.e_phnum, "the program header table");
  std::vector<const Elf64_Phdr*> loads;
  std::size_t dynamics = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Elf64_Phdr& p = segments[i];
    const std::string what = "segment " + n(i);
    if (!file.contains(p.p_offset, p.p_filesz))
      refuse(what + " (offset " + n(p.p_offset) + ", " + n(p.p_filesz) +
             " bytes) runs past the end of the file (" + n(file.size()) + " bytes)");
    if (p.p_filesz > p.p_memsz) refuse(what + " is larger in the file than in memory");
    if (p.p_vaddr > UINT64_MAX - p.p_memsz) refuse(what + "'s address range wraps around");
    if (p.p_align > 1 &&
        ((p.p_align & (p.p_align - 1)) != 0 || p.p_vaddr % p.p_align != p.p_offset % p.p_align))
      refuse(what + " has an invalid alignment");
    if (p.p_type != PT_LOAD) continue;
    if (p.p_filesz != p.p_memsz && !(p.p_flags & PF_W))
      refuse(what + " (PT_LOAD) is read-only but has memory beyond its file bytes");
    if (!loads.empty() && p.p_vaddr < loads.back()->p_vaddr + loads.back()->p_memsz)
      refuse(what + " (PT_LOAD) overlaps or precedes the loadable segment before it");
    loads.push_back(&p);
  }
  if (loads.empty()) refuse("has no loadable segment");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Elf64_Phdr& p = segments[i];
    dynamics += p.p_type == PT_DYNAMIC;
    if (p.p_type == PT_LOAD || p.p_memsz == 0) continue;
    const Elf64_Phdr* home = nullptr;
    for (const Elf64_Phdr* l : loads)
      if (p.p_vaddr >= l->p_vaddr && p.p_vaddr + p.p_memsz <= l->p_vaddr + l->p_memsz) home = l;
    if (!home) refuse("segment " + n(i) + " (type " + n(p.p_type) + ") lies outside the loadable segments");
    if (p.p_filesz > 0 && p.p_offset - home->p_offset != p.p_vaddr - home->p_vaddr)
      refuse("segment " + n(i) + " (type " + n(p.p_type) +
             ")'s file offset and address disagree with its loadable segment");
  }
  if (dynamics != 1) refuse("has " + n(dynamics) + " dynamic segments, not 1");
  return segments;
}

// The section headers describe the loaded image a second time. A linker keeps both in step,
// so a disagreement is damage: code the segments would map without execute permission, or
// a dynamic section the loader would read from somewhere else.
void check_sections_against_segments(const std::vector<Elf64_Shdr>& sections,
                                     const std::vector<Elf64_Phdr>& segments) {
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Elf64_Shdr& s = sections[i];
    if (!(s.sh_flags & SHF_ALLOC) || s.sh_size == 0 || (s.sh_flags & SHF_TLS)) continue;
    const Elf64_Phdr* home = nullptr;
    for (const Elf64_Phdr& p : segments)
      if (p.p_type == PT_LOAD && s.sh_addr >= p.p_vaddr && s.sh_size <= p.p_memsz &&
          s.sh_addr - p.p_vaddr <= p.p_memsz - s.sh_size)
        home = &p;
    if (!home) refuse(section_text(i) + " lies outside the loadable segments");
    if (s.sh_type != SHT_NOBITS && s.sh_offset - home->p_offset != s.sh_addr - home->p_vaddr)
      refuse(section_text(i) + "'s file offset and address disagree with its segment's");
    if (((s.sh_flags & SHF_EXECINSTR) && !(home->p_flags & PF_X)) ||
        ((s.sh_flags & SHF_WRITE) && !(home->p_flags & PF_W)))
      refuse(section_text(i) + " needs permissions its segment does not give");
    if (s.sh_type == SHT_DYNAMIC) {
      bool matched = false;
      for (const Elf64_Phdr& p : segments)
        matched = matched || (p.p_type == PT_DYNAMIC && p.p_vaddr == s.sh_addr && p.p_offset == s.sh_offset);
      if (!matched)
        refuse("the dynamic section (" + section_text(i) + ") is not where the dynamic segment says");
    }
  }
}

}  // namespace

std::string not_a_regular_file(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT || errno == ENOTDIR ? "does not exist"
                                               : std::string("cannot be examined: ") + std::strerror(errno);
  return file_type_text(st.st_mode);
}

ElfFile ElfFile::read(const std::filesystem::path& path) {
  if (const std::string problem = not_a_regular_file(path); !problem.empty()) refuse(problem);
  const Reader file(path);

  unsigned char magic[SELFMAG] = {};
  if (file.size() < SELFMAG)
    refuse("not an ELF shared library (" + n(file.size()) + " bytes, no ELF magic number)");
  file.read(0, SELFMAG, magic, "the ELF magic number");
  if (std::memcmp(magic, ELFMAG, SELFMAG) != 0)
    refuse("not an ELF shared library (it does not begin with the ELF magic number)");
  Elf64_Ehdr h{};
  if (file.size() < sizeof h)
    refuse("truncated: " + n(file.size()) + " bytes, shorter than an ELF header (" + n(sizeof h) + ")");
  file.read(0, sizeof h, &h, "the ELF header");
  if (h.e_ident[EI_CLASS] != ELFCLASS64)
    refuse(h.e_ident[EI_CLASS] == ELFCLASS32 ? "a 32-bit ELF file; this pois is 64-bit"
                                             : "unknown ELF class " + n(h.e_ident[EI_CLASS]));
  if (h.e_ident[EI_DATA] != host_data)
    refuse("ELF byte order " + n(h.e_ident[EI_DATA]) + " is not this machine's");
  if (h.e_ident[EI_VERSION] != EV_CURRENT || h.e_version != EV_CURRENT) refuse("unknown ELF version");
  if (h.e_type != ET_DYN)
    refuse("not a shared library (ELF type " + n(h.e_type) + ", a library is " + n(ET_DYN) + ")");
  if (host_machine != EM_NONE && h.e_machine != host_machine)
    refuse("built for ELF machine " + n(h.e_machine) + "; this machine is " + n(host_machine));
  if (h.e_ehsize != sizeof h) refuse("ELF header size is " + n(h.e_ehsize) + ", not " + n(sizeof h));
  const auto segments = check_program_headers(file, h);

  // Sections: the component aliases are found by the section they lie in.
  if (h.e_shoff == 0 || h.e_shnum == 0) refuse("has no section header table");
  if (h.e_shentsize != sizeof(Elf64_Shdr))
    refuse("section header entry size is " + n(h.e_shentsize) + ", not " + n(sizeof(Elf64_Shdr)));
  const auto sections = file.read_array<Elf64_Shdr>(h.e_shoff, h.e_shnum, "the section header table");
  if (h.e_shstrndx >= sections.size())
    refuse("section name table index " + n(h.e_shstrndx) + " is outside the " + n(sections.size()) +
           " sections");
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Elf64_Shdr& s = sections[i];
    if (s.sh_type != SHT_NULL && s.sh_type != SHT_NOBITS && !file.contains(s.sh_offset, s.sh_size))
      refuse(section_text(i) + " (offset " + n(s.sh_offset) + ", " + n(s.sh_size) +
             " bytes) runs past the end of the file (" + n(file.size()) + " bytes)");
  }
  check_sections_against_segments(sections, segments);
  const auto names = read_string_table(file, sections, h.e_shstrndx, "the section name table");

  ElfFile out;
  out.section_names_.reserve(sections.size());
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (sections[i].sh_name >= names.size())
      refuse(section_text(i) + "'s name offset " + n(sections[i].sh_name) +
             " is outside the section name table (" + n(names.size()) + " bytes)");
    out.section_names_.emplace_back(names.data() + sections[i].sh_name);
  }

  // Both tables are checked; names come from the full table where there is one (its order,
  // the linker's, is the order components are listed in), else from the dynamic one.
  std::vector<Symbol> full, dynamic;
  std::size_t full_tables = 0, dynamic_tables = 0;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Elf64_Shdr& s = sections[i];
    if (s.sh_type != SHT_SYMTAB && s.sh_type != SHT_DYNSYM) continue;
    const std::string what = "symbol table " + out.section_names_[i] + " (" + section_text(i) + ")";
    if (++(s.sh_type == SHT_SYMTAB ? full_tables : dynamic_tables) > 1)
      refuse(std::string("has more than one ") + (s.sh_type == SHT_SYMTAB ? "full" : "dynamic") +
             " symbol table");
    if (s.sh_entsize != sizeof(Elf64_Sym))
      refuse(what + " has entries of " + n(s.sh_entsize) + " bytes, not " + n(sizeof(Elf64_Sym)));
    if (s.sh_size % sizeof(Elf64_Sym) != 0) refuse(what + " is not a whole number of entries");
    if (s.sh_link >= sections.size())
      refuse(what + " links to section " + n(s.sh_link) + ", which does not exist");
    const auto strings = read_string_table(file, sections, s.sh_link, "the string table of " + what);
    const auto symbols = file.read_array<Elf64_Sym>(s.sh_offset, s.sh_size / sizeof(Elf64_Sym), what);
    for (std::size_t k = 0; k < symbols.size(); ++k) {
      const Elf64_Sym& sym = symbols[k];
      if (sym.st_name >= strings.size())
        refuse(what + ": symbol " + n(k) + "'s name offset " + n(sym.st_name) +
               " is outside its string table (" + n(strings.size()) + " bytes)");
      const bool exported = ELF64_ST_BIND(sym.st_info) != STB_LOCAL &&
                            ELF64_ST_VISIBILITY(sym.st_other) == STV_DEFAULT && sym.st_size != 0 &&
                            sym.st_shndx != SHN_UNDEF && sym.st_shndx < sections.size() &&
                            ELF64_ST_TYPE(sym.st_info) != STT_TLS && strings[sym.st_name] != '\0';
      if (!exported) continue;
      const std::string name(strings.data() + sym.st_name);
      const Elf64_Shdr& home = sections[sym.st_shndx];
      if (sym.st_value < home.sh_addr || sym.st_size > home.sh_size ||
          sym.st_value - home.sh_addr > home.sh_size - sym.st_size)
        refuse(what + ": symbol " + name + " lies outside its section");
      (s.sh_type == SHT_SYMTAB ? full : dynamic).push_back({name, sym.st_shndx});
    }
  }
  out.exported_ = full_tables > 0 ? std::move(full) : std::move(dynamic);
  return out;
}

std::vector<std::string> ElfFile::exported_symbols(std::string_view section) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < section_names_.size(); ++i) {
    if (section_names_[i] != section) continue;
    for (const auto& s : exported_)
      if (s.section == i) out.push_back(s.name);
    break;  // the first section of that name, as the linker places the aliases
  }
  return out;
}

}  // namespace pois

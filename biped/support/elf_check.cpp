#include "biped/support/elf_check.hpp"

#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

namespace biped {

namespace {

using Ehdr = ElfW(Ehdr);
using Phdr = ElfW(Phdr);
using Shdr = ElfW(Shdr);

// The ELF machine this program runs as (a library for another cannot load).
#if defined(__x86_64__)
constexpr std::uint16_t kNativeMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr std::uint16_t kNativeMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr std::uint16_t kNativeMachine = EM_386;
#else
constexpr std::uint16_t kNativeMachine = EM_NONE;  // not checked
#endif
constexpr int kNativeClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
constexpr int kNativeByteOrder = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;

using Defect = std::optional<std::string>;

// The file, read with pread (a mapping of a truncated file raises SIGBUS where a read fails).
class FileReader {
 public:
  explicit FileReader(const std::string& path)
      : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)), open_error_(fd_ < 0 ? errno : 0) {}
  FileReader(const FileReader&) = delete;
  FileReader& operator=(const FileReader&) = delete;
  ~FileReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  int descriptor() const { return fd_; }
  int openError() const { return open_error_; }  // errno of a failed open, else 0
  // Reads exactly `bytes` bytes at `offset`; false at the end of the file or on an error.
  bool readAt(std::uint64_t offset, void* into, std::size_t bytes) const {
    std::size_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::pread(fd_, static_cast<char*>(into) + done, bytes - done, static_cast<off_t>(offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

 private:
  int fd_;
  int open_error_;
};

// Does [offset, offset + count * entry_bytes) lie inside a file of `file_bytes` bytes (no overflow)?
bool inside(std::uint64_t offset, std::uint64_t count, std::uint64_t entry_bytes, std::uint64_t file_bytes) {
  if (offset > file_bytes) return false;
  if (entry_bytes != 0 && count > (file_bytes - offset) / entry_bytes) return false;
  return true;
}

std::string byteRange(std::uint64_t offset, std::uint64_t bytes) {
  return "bytes " + std::to_string(offset) + ".." + std::to_string(offset + bytes);
}

// The end of every "lies at bytes a..b" message.
std::string truncatedAt(std::uint64_t file_bytes) {
  return ", the file has " + std::to_string(file_bytes) + " bytes: truncated (an incomplete copy?); copy or rebuild the plugin";
}

// The file's size in bytes, or why it cannot be read as one.
Defect regularFileSize(const FileReader& file, std::uint64_t& file_bytes) {
  if (file.descriptor() < 0) return std::string("cannot be opened: ") + std::strerror(file.openError());
  struct stat st {};
  if (::fstat(file.descriptor(), &st) != 0) return std::string("cannot be read: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return std::string("not a regular file");
  file_bytes = static_cast<std::uint64_t>(st.st_size);
  return std::nullopt;
}

// The ELF magic and a whole ELF header, read into `header`.
Defect readElfHeader(const FileReader& file, std::uint64_t file_bytes, Ehdr& header) {
  if (file_bytes == 0) return std::string("the file is empty (0 bytes), not a shared library");
  unsigned char magic[SELFMAG] = {};
  if (file_bytes < SELFMAG || !file.readAt(0, magic, SELFMAG) || std::memcmp(magic, ELFMAG, SELFMAG) != 0)
    return std::string("not an ELF file (it does not start with \\x7fELF; a text file or another format named like a library?)");
  if (file_bytes < sizeof(Ehdr))
    return "truncated: " + std::to_string(file_bytes) + " bytes, shorter than an ELF header (" +
           std::to_string(sizeof(Ehdr)) + " bytes); an incomplete copy? Copy or rebuild the plugin";
  if (!file.readAt(0, &header, sizeof header)) return std::string("cannot read its ELF header");
  return std::nullopt;
}

std::string classText(int elf_class) {
  return elf_class == ELFCLASS32 ? "32-bit" : elf_class == ELFCLASS64 ? "64-bit" : "unknown-class";
}

// The header describes a shared object this program can load: its class, byte order, version,
// type and machine.
Defect foreignOrNotShared(const Ehdr& header) {
  if (header.e_ident[EI_CLASS] != kNativeClass)
    return "a " + classText(header.e_ident[EI_CLASS]) + " ELF file; this program is " + classText(kNativeClass);
  if (header.e_ident[EI_DATA] != kNativeByteOrder) return std::string("an ELF file of the other byte order than this program's");
  if (header.e_ident[EI_VERSION] != EV_CURRENT || header.e_version != EV_CURRENT)
    return std::string("an ELF file of an unknown version");
  if (header.e_type != ET_DYN)
    return std::string("an ELF ") +
           (header.e_type == ET_EXEC ? "executable" : header.e_type == ET_REL ? "object file (.o)" : "file") +
           ", not a shared object; build the plugin as a shared library (CMake: add_library(NAME MODULE ...))";
  if (kNativeMachine != EM_NONE && header.e_machine != kNativeMachine)
    return "built for another machine (ELF e_machine " + std::to_string(header.e_machine) + ", this program's is " +
           std::to_string(kNativeMachine) + ")";
  return std::nullopt;
}

// The program and section header tables are well formed and inside the file.
Defect headerTablesOutside(const Ehdr& header, std::uint64_t file_bytes) {
  if (header.e_ehsize < sizeof(Ehdr)) return "a malformed ELF header (e_ehsize " + std::to_string(header.e_ehsize) + ")";
  if (header.e_phnum == 0) return std::string("an ELF file without program headers: nothing to load");
  if (header.e_phentsize != sizeof(Phdr))
    return "malformed program headers (entry size " + std::to_string(header.e_phentsize) + ")";
  if (!inside(header.e_phoff, header.e_phnum, header.e_phentsize, file_bytes))
    return "its program headers lie at " + byteRange(header.e_phoff, std::uint64_t(header.e_phnum) * header.e_phentsize) +
           truncatedAt(file_bytes);
  if (header.e_shoff == 0 && header.e_shnum == 0) return std::nullopt;  // no section headers (allowed)
  if (header.e_shnum != 0 && header.e_shentsize != sizeof(Shdr))
    return "malformed section headers (entry size " + std::to_string(header.e_shentsize) + ")";
  if (!inside(header.e_shoff, header.e_shnum, header.e_shentsize, file_bytes))
    return "its section headers lie at " + byteRange(header.e_shoff, std::uint64_t(header.e_shnum) * header.e_shentsize) +
           truncatedAt(file_bytes);
  return std::nullopt;
}

// Every segment's bytes inside the file, an executable segment wholly in the file and a dynamic
// segment among them.
Defect segmentsOutside(const std::vector<Phdr>& segments, std::uint64_t file_bytes) {
  bool dynamic = false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Phdr& segment = segments[i];
    if (segment.p_type == PT_DYNAMIC) dynamic = true;
    if (!inside(segment.p_offset, 1, segment.p_filesz, file_bytes))
      return "its segment " + std::to_string(i) + " lies at " + byteRange(segment.p_offset, segment.p_filesz) +
             truncatedAt(file_bytes);
    if (segment.p_type != PT_LOAD) continue;
    if (segment.p_filesz > segment.p_memsz)
      return "a malformed segment " + std::to_string(i) + " (more bytes in the file than in memory)";
    // Only data may be filled with zeros past the file's bytes; code so cut would run zeros.
    if ((segment.p_flags & PF_X) && segment.p_filesz != segment.p_memsz)
      return "a damaged executable segment " + std::to_string(i) + " (" + std::to_string(segment.p_filesz) +
             " bytes in the file, " + std::to_string(segment.p_memsz) + " in memory); copy or rebuild the plugin";
  }
  if (!dynamic) return std::string("an ELF file without a dynamic segment: not a shared library");
  return std::nullopt;
}

// Does [address, address + bytes) lie in the part of a loadable segment that the file fills?
bool fileBacked(const std::vector<Phdr>& segments, std::uint64_t address, std::uint64_t bytes) {
  for (const Phdr& segment : segments)
    if (segment.p_type == PT_LOAD && address >= segment.p_vaddr && address - segment.p_vaddr <= segment.p_filesz &&
        bytes <= segment.p_filesz - (address - segment.p_vaddr))
      return true;
  return false;
}

// The dynamic-section entries the loader reads through as addresses, each with the entry that
// gives its size (DT_NULL: none; one entry's worth is checked).
struct AddressEntry {
  std::int64_t tag;
  const char* name;
  std::int64_t size_tag;
  std::uint64_t minimum_bytes;
};
constexpr AddressEntry kAddressEntries[] = {
    {DT_STRTAB, "DT_STRTAB", DT_STRSZ, 1},
    {DT_SYMTAB, "DT_SYMTAB", DT_NULL, sizeof(ElfW(Sym))},
    {DT_HASH, "DT_HASH", DT_NULL, 8},
    {DT_GNU_HASH, "DT_GNU_HASH", DT_NULL, 16},
    {DT_RELA, "DT_RELA", DT_RELASZ, 0},
    {DT_REL, "DT_REL", DT_RELSZ, 0},
    {DT_JMPREL, "DT_JMPREL", DT_PLTRELSZ, 0},
    {DT_PLTGOT, "DT_PLTGOT", DT_NULL, sizeof(void*)},
    {DT_INIT, "DT_INIT", DT_NULL, 1},
    {DT_FINI, "DT_FINI", DT_NULL, 1},
    {DT_INIT_ARRAY, "DT_INIT_ARRAY", DT_INIT_ARRAYSZ, 0},
    {DT_FINI_ARRAY, "DT_FINI_ARRAY", DT_FINI_ARRAYSZ, 0},
    {DT_PREINIT_ARRAY, "DT_PREINIT_ARRAY", DT_PREINIT_ARRAYSZ, 0},
    {DT_VERSYM, "DT_VERSYM", DT_NULL, 2},
    {DT_VERDEF, "DT_VERDEF", DT_NULL, sizeof(ElfW(Verdef))},
    {DT_VERNEED, "DT_VERNEED", DT_NULL, sizeof(ElfW(Verneed))},
};

// Every address in the dynamic section inside the file's loaded bytes, with its size: the loader
// follows them before anything can check it, and a damaged one (an entry patched far outside
// the file) ends dlopen with SIGSEGV. The names in DT_NEEDED, DT_SONAME and DT_RUNPATH inside
// the string table.
Defect dynamicEntriesOutside(const FileReader& file, const std::vector<Phdr>& segments) {
  using Dyn = ElfW(Dyn);
  const Phdr* dynamic_segment = nullptr;
  for (const Phdr& segment : segments)
    if (segment.p_type == PT_DYNAMIC) dynamic_segment = &segment;
  if (!dynamic_segment) return std::nullopt;
  std::vector<Dyn> entries(dynamic_segment->p_filesz / sizeof(Dyn));
  if (!entries.empty() && !file.readAt(dynamic_segment->p_offset, entries.data(), entries.size() * sizeof(Dyn)))
    return std::string("cannot read its dynamic section");
  const auto value = [&entries](std::int64_t tag) -> std::optional<std::uint64_t> {
    for (const Dyn& entry : entries) {
      if (entry.d_tag == DT_NULL) break;
      if (entry.d_tag == tag) return entry.d_un.d_val;
    }
    return std::nullopt;
  };
  const auto damaged = [](const std::string& what) {
    return "a damaged dynamic section: " + what + "; copy or rebuild the plugin";
  };
  for (const AddressEntry& e : kAddressEntries) {
    const std::optional<std::uint64_t> address = value(e.tag);
    if (!address) continue;
    const std::uint64_t bytes = e.size_tag == DT_NULL ? e.minimum_bytes : value(e.size_tag).value_or(0);
    if (!fileBacked(segments, *address, bytes))
      return damaged(std::string(e.name) + " points to address " + std::to_string(*address) + " (" +
                     std::to_string(bytes) + " bytes), outside every segment's bytes in the file");
  }
  const std::uint64_t string_bytes = value(DT_STRSZ).value_or(0);
  for (const Dyn& entry : entries) {
    if (entry.d_tag == DT_NULL) break;
    if ((entry.d_tag == DT_NEEDED || entry.d_tag == DT_SONAME || entry.d_tag == DT_RUNPATH || entry.d_tag == DT_RPATH) &&
        entry.d_un.d_val >= string_bytes)
      return damaged("a library name at offset " + std::to_string(entry.d_un.d_val) + " of a string table of " +
                     std::to_string(string_bytes) + " bytes");
  }
  return std::nullopt;
}

// Every section's bytes inside the file (sections that occupy none excepted).
Defect sectionsOutside(const FileReader& file, const Ehdr& header, std::uint64_t file_bytes) {
  std::vector<Shdr> sections(header.e_shnum);
  if (!sections.empty() && !file.readAt(header.e_shoff, sections.data(), sections.size() * sizeof(Shdr)))
    return std::string("cannot read its section headers");
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Shdr& section = sections[i];
    if (section.sh_type != SHT_NOBITS && section.sh_type != SHT_NULL &&
        !inside(section.sh_offset, 1, section.sh_size, file_bytes))
      return "its section " + std::to_string(i) + " lies at " + byteRange(section.sh_offset, section.sh_size) +
             truncatedAt(file_bytes);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> whyNotACompleteSharedObject(const std::string& path) {
  const FileReader file(path);
  std::uint64_t file_bytes = 0;
  Ehdr header{};
  if (Defect d = regularFileSize(file, file_bytes)) return d;
  if (Defect d = readElfHeader(file, file_bytes, header)) return d;
  if (Defect d = foreignOrNotShared(header)) return d;
  if (Defect d = headerTablesOutside(header, file_bytes)) return d;
  std::vector<Phdr> segments(header.e_phnum);
  if (!file.readAt(header.e_phoff, segments.data(), segments.size() * sizeof(Phdr)))
    return std::string("cannot read its program headers");
  if (Defect d = segmentsOutside(segments, file_bytes)) return d;
  if (Defect d = sectionsOutside(file, header, file_bytes)) return d;
  return dynamicEntriesOutside(file, segments);
}

}  // namespace biped

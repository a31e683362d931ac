// Copies of a shared library with one header field changed, for the tests of the ELF check and
// the plugin loader: each models a damaged file (a bad copy, a corrupted disk, a hostile file).
#pragma once

#include <catch2/catch.hpp>

#include <elf.h>
#include <link.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace biped::test {

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

template <class Header>
Header headerAt(const std::string& bytes, std::uint64_t offset) {
  Header h{};
  std::memcpy(&h, bytes.data() + offset, sizeof h);
  return h;
}

template <class Header>
void putHeader(std::string& bytes, std::uint64_t offset, const Header& h) {
  std::memcpy(bytes.data() + offset, &h, sizeof h);
}

// The library with its ELF header changed by `patch`.
template <class Patch>
std::string withElfHeader(const std::string& library, Patch patch) {
  ElfW(Ehdr) header = headerAt<ElfW(Ehdr)>(library, 0);
  patch(header);
  std::string patched = library;
  putHeader(patched, 0, header);
  return patched;
}

// The library with its first program header of type `type` for which `select` holds changed by `patch`.
template <class Patch, class Select>
std::string withSegment(const std::string& library, ElfW(Word) type, Patch patch, Select select) {
  const ElfW(Ehdr) header = headerAt<ElfW(Ehdr)>(library, 0);
  std::string patched = library;
  for (int i = 0; i < header.e_phnum; ++i) {
    const std::uint64_t offset = header.e_phoff + std::uint64_t(i) * sizeof(ElfW(Phdr));
    ElfW(Phdr) segment = headerAt<ElfW(Phdr)>(library, offset);
    if (segment.p_type != type || !select(segment)) continue;
    patch(segment);
    putHeader(patched, offset, segment);
    return patched;
  }
  FAIL("no segment of type " << type);
  return patched;
}

template <class Patch>
std::string withSegment(const std::string& library, ElfW(Word) type, Patch patch) {
  return withSegment(library, type, patch, [](const ElfW(Phdr)&) { return true; });
}

// The library with the value of its dynamic-section entry `tag` set to `value`.
inline std::string withDynamicEntry(const std::string& library, ElfW(Sxword) tag, std::uint64_t value) {
  const ElfW(Ehdr) header = headerAt<ElfW(Ehdr)>(library, 0);
  std::string patched = library;
  for (int i = 0; i < header.e_phnum; ++i) {
    const ElfW(Phdr) segment = headerAt<ElfW(Phdr)>(library, header.e_phoff + std::uint64_t(i) * sizeof(ElfW(Phdr)));
    if (segment.p_type != PT_DYNAMIC) continue;
    for (std::uint64_t at = segment.p_offset; at + sizeof(ElfW(Dyn)) <= segment.p_offset + segment.p_filesz;
         at += sizeof(ElfW(Dyn))) {
      ElfW(Dyn) entry = headerAt<ElfW(Dyn)>(library, at);
      if (entry.d_tag == DT_NULL) break;
      if (entry.d_tag != tag) continue;
      entry.d_un.d_val = value;
      putHeader(patched, at, entry);
      return patched;
    }
  }
  FAIL("no dynamic entry with tag " << tag);
  return patched;
}

// The dynamic-section entries the ELF check follows, which a shared library built by GCC has.
struct DynamicAddressTag {
  ElfW(Sxword) tag;
  const char* name;
};
inline constexpr DynamicAddressTag kDynamicAddressTags[] = {{DT_STRTAB, "DT_STRTAB"}, {DT_SYMTAB, "DT_SYMTAB"},
                                                            {DT_GNU_HASH, "DT_GNU_HASH"}, {DT_RELA, "DT_RELA"},
                                                            {DT_JMPREL, "DT_JMPREL"}, {DT_INIT_ARRAY, "DT_INIT_ARRAY"}};

}  // namespace biped::test

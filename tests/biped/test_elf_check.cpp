// The ELF check run before dlopen (biped/support/elf_check.hpp): a real shared object passes; a
// truncated copy, a text file and a header patched to another class, byte order, type or machine,
// or with broken tables are refused with a message saying which.
#include "biped/support/elf_check.hpp"
#include "support/elf_patching.hpp"

#include <catch2/catch.hpp>

#include <dlfcn.h>
#include <elf.h>
#include <link.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace biped;
using namespace biped::test;

namespace {

// The C library this test runs with: a complete shared object of this machine on any system.
std::string sharedLibraryOfThisProcess() {
  Dl_info info{};
  REQUIRE(dladdr(reinterpret_cast<void*>(&dladdr), &info) != 0);
  REQUIRE(info.dli_fname != nullptr);
  return info.dli_fname;
}

// A scratch folder, removed with its files.
struct ScratchFolder {
  std::filesystem::path path;
  ScratchFolder() {
    char pattern[] = "/tmp/biped_test_elf_check_XXXXXX";
    REQUIRE(mkdtemp(pattern));
    path = pattern;
  }
  ~ScratchFolder() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string file = (path / name).string();
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
  }
};

void refused(const std::string& path, const std::string& why) {
  const std::optional<std::string> defect = whyNotACompleteSharedObject(path);
  INFO(path << " should be refused: " << why);
  REQUIRE(defect.has_value());
  INFO("refused: " << *defect);
  CHECK(defect->find(why) != std::string::npos);
}

}  // namespace

TEST_CASE("A complete shared object passes the ELF check") {
  CHECK(whyNotACompleteSharedObject(sharedLibraryOfThisProcess()) == std::nullopt);
}

TEST_CASE("Truncated copies, text, empty files and what is no file are refused by the ELF check") {
  const ScratchFolder scratch;
  const std::string library = fileBytes(sharedLibraryOfThisProcess());
  REQUIRE(library.size() > 100000);
  // Cut inside the magic, the ELF header, the program headers, the segments, the section headers, one byte short.
  for (const std::size_t length : {std::size_t(1), std::size_t(3), std::size_t(4), std::size_t(63), std::size_t(64),
                                   std::size_t(100), std::size_t(4096), library.size() / 2, library.size() - 64,
                                   library.size() - 1}) {
    const std::string path = scratch.write("truncated_" + std::to_string(length) + ".so", library.substr(0, length));
    refused(path, length < SELFMAG ? "not an ELF file" : "truncated");
  }
  refused(scratch.write("empty.so", ""), "the file is empty (0 bytes)");
  refused(scratch.write("text.so", "This is not a library.\n"), "not an ELF file (it does not start with \\x7fELF");
  refused((scratch.path / "missing.so").string(), "cannot be opened: No such file or directory");
  refused(scratch.path.string(), "not a regular file");
}

TEST_CASE("ELF headers of another class, byte order, type or machine are refused, naming it") {
  const ScratchFolder scratch;
  const std::string library = fileBytes(sharedLibraryOfThisProcess());
  const bool native64 = sizeof(void*) == 8;
  refused(scratch.write("other_class.so", withElfHeader(library, [&](auto& h) {
                          h.e_ident[EI_CLASS] = native64 ? ELFCLASS32 : ELFCLASS64;
                        })),
          std::string(native64 ? "a 32-bit ELF file; this program is 64-bit" : "a 64-bit ELF file; this program is 32-bit"));
  refused(scratch.write("bad_class.so", withElfHeader(library, [](auto& h) { h.e_ident[EI_CLASS] = 7; })),
          "unknown-class ELF file; this program is ");
  refused(scratch.write("byte_order.so", withElfHeader(library, [](auto& h) {
                          h.e_ident[EI_DATA] = h.e_ident[EI_DATA] == ELFDATA2LSB ? ELFDATA2MSB : ELFDATA2LSB;
                        })),
          "the other byte order");
  refused(scratch.write("version.so", withElfHeader(library, [](auto& h) { h.e_version = 2; })), "unknown version");
  refused(scratch.write("executable.so", withElfHeader(library, [](auto& h) { h.e_type = ET_EXEC; })),
          "an ELF executable, not a shared object; build the plugin as a shared library");
  refused(scratch.write("object.so", withElfHeader(library, [](auto& h) { h.e_type = ET_REL; })),
          "an ELF object file (.o), not a shared object");
  refused(scratch.write("machine.so", withElfHeader(library, [](auto& h) {
                          h.e_machine = h.e_machine == EM_X86_64 ? EM_AARCH64 : EM_X86_64;
                        })),
          "built for another machine (ELF e_machine");
}

TEST_CASE("Broken program and section header tables are refused before anything reads through them") {
  const ScratchFolder scratch;
  const std::string library = fileBytes(sharedLibraryOfThisProcess());
  const std::string size = std::to_string(library.size());
  refused(scratch.write("ehsize.so", withElfHeader(library, [](auto& h) { h.e_ehsize = 10; })),
          "a malformed ELF header (e_ehsize 10)");
  refused(scratch.write("no_segments.so", withElfHeader(library, [](auto& h) { h.e_phnum = 0; })),
          "without program headers");
  refused(scratch.write("phentsize.so", withElfHeader(library, [](auto& h) { h.e_phentsize = 7; })),
          "malformed program headers (entry size 7)");
  refused(scratch.write("phoff.so", withElfHeader(library, [&](auto& h) { h.e_phoff = library.size() - 8; })),
          "its program headers lie at bytes " + std::to_string(library.size() - 8) + "..");
  refused(scratch.write("shentsize.so", withElfHeader(library, [](auto& h) { h.e_shentsize = 7; })),
          "malformed section headers (entry size 7)");
  refused(scratch.write("shoff.so", withElfHeader(library, [&](auto& h) { h.e_shoff = library.size(); })),
          "its section headers lie at bytes " + size + "..");
  const std::string segment_outside =
      scratch.write("segment.so", withSegment(library, PT_LOAD, [&](auto& s) { s.p_offset = library.size(); }));
  refused(segment_outside, "its segment ");
  refused(segment_outside, " lies at bytes " + size + "..");
  refused(segment_outside, ", the file has " + size + " bytes: truncated (an incomplete copy?); copy or rebuild the plugin");
  refused(scratch.write("memsz.so", withSegment(library, PT_LOAD, [](auto& s) { s.p_memsz = s.p_filesz - 1; })),
          "(more bytes in the file than in memory)");
  refused(scratch.write("no_dynamic.so", withSegment(library, PT_DYNAMIC, [](auto& s) { s.p_type = PT_NULL; })),
          "without a dynamic segment: not a shared library");
}

// A dynamic-section address patched far outside the file made dlopen die of SIGSEGV (issue 23),
// as did an executable segment cut to 16 bytes in the file.
TEST_CASE("Dynamic-section addresses outside the file and a cut executable segment are refused, naming them") {
  const ScratchFolder scratch;
  const std::string library = fileBytes(sharedLibraryOfThisProcess());
  const std::uint64_t far = std::uint64_t(library.size()) * 64;
  for (const DynamicAddressTag& entry : kDynamicAddressTags)
    refused(scratch.write(std::string(entry.name) + ".so", withDynamicEntry(library, entry.tag, far)),
            std::string("a damaged dynamic section: ") + entry.name + " points to address " + std::to_string(far));
  refused(scratch.write("strsz.so", withDynamicEntry(library, DT_STRSZ, far)), "DT_STRTAB points to address");
  refused(scratch.write("needed.so", withDynamicEntry(library, DT_NEEDED, far)),
          "a library name at offset " + std::to_string(far) + " of a string table of");
  refused(scratch.write("code_cut.so",
                        withSegment(library, PT_LOAD, [](auto& s) { s.p_filesz = 16; },
                                    [](const ElfW(Phdr)& s) { return (s.p_flags & PF_X) != 0; })),
          "a damaged executable segment ");
}

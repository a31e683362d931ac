// A check, before dlopen, that a file is a complete shared object of this machine.
//
// dlopen maps the file and reads its headers and segments through the mapping: a file cut short
// (a copy that did not finish, `head -c 20000 plugin.so`) makes it read past the end of the
// mapping, and the process dies of SIGBUS inside dlopen instead of getting an error. This check
// reads the file with pread, never through a mapping, and refuses what would make dlopen do so.
//
// What it checks, in this order: a regular file, not empty; the ELF magic; a whole ELF header;
// the header of this program's class (32/64-bit), byte order and ELF version; a shared object
// (ET_DYN), not an executable or an object file; this program's machine; a sane header size;
// program headers present, of the expected entry size, their table inside the file; the section
// header table inside the file; every segment's file range inside the file, no loadable segment
// with more bytes in the file than in memory, no executable segment with fewer, and a dynamic
// segment; every section's file range inside the file; every address the dynamic section gives
// the loader (string and symbol tables, hash tables, relocations, initializers, version tables)
// inside a segment's bytes in the file with the size it declares, and its library names inside
// its string table.
//
// What it cannot catch: anything dlopen itself reports as an error (an undefined symbol, a
// missing dependency); bytes corrupted inside the file's bounds (a symbol table of garbage,
// broken relocations) and code that runs at load time (a library whose own constructor crashes).
// The plugin loader therefore loads a plugin in a separate process first
// (controllers/plugin_loader.hpp); this check gives the reason for a file that would crash there.
#pragma once

#include <optional>
#include <string>

namespace biped {

// Why the file at `path` is not a complete shared object of this machine, in words for the user
// who named it ("its section headers lie at bytes 14064..15920, the file has 10000 bytes:
// truncated (an incomplete copy?); copy or rebuild the plugin"); std::nullopt when it is one.
// The advice is a plugin author's: the plugin loader (controllers/plugin_loader.hpp) is its user.
std::optional<std::string> whyNotACompleteSharedObject(const std::string& path);

}  // namespace biped

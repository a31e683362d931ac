// Shared by the fuzz targets (tests/fuzz/README.md): the parsers under test take a path, so an
// input is written to a file of its own first; every std::exception is a refusal (what a bad
// file should get), anything else (a signal, a sanitizer report, another exception, a timeout)
// is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace biped::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A fresh directory per process (/tmp/biped-fuzz-<pid>), removed at exit; `name` inside it.
inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    std::string d = "/tmp/biped-fuzz-" + std::to_string(::getpid());
    std::system(("mkdir -p '" + d + "'").c_str());
    static const std::string removed = d;
    std::atexit([] { std::system(("rm -rf '" + removed + "'").c_str()); });
    return d;
  }();
  const std::string path = dir + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// Runs `parse`, accepting a std::exception as the parser's refusal.
template <class F>
void refusalOrSuccess(F&& parse) {
  try {
    parse();
  } catch (const std::exception&) {
  }
}

}  // namespace biped::fuzz

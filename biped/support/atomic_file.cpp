#include "biped/support/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace biped {

namespace {

std::string cause(int error) { return error ? std::strerror(error) : "the stream reported an error"; }

}  // namespace

std::string temporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

AtomicFile::AtomicFile(std::string path, std::ios::openmode mode) : path_(std::move(path)), temp_(temporaryPathFor(path_)) {
  errno = 0;
  out_.open(temp_, mode | std::ios::trunc);
  if (!out_)
    throw std::runtime_error(path_ + ": cannot write (" + cause(errno) +
                             "; does its directory exist and is it writable?)");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::remove(temp_.c_str());
}

namespace {

void syncFile(const std::string& temporary, const std::string& path) {
  errno = 0;
  const int fd = ::open(temporary.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(path + ": writing failed (" + cause(error) + "); the file was not written");
  }
  ::close(fd);
}

void renameFile(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot replace it (" + cause(errno) + ")");
}

}  // namespace

void AtomicFile::commitFile(const std::string& temporary, const std::string& path) {
  try {
    syncFile(temporary, path);
    renameFile(temporary, path);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
}

void AtomicFile::complete() {
  errno = 0;
  out_.flush();
  int error = out_ ? 0 : errno;
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written || !out_) {
    if (!error) error = errno;
    throw std::runtime_error(path_ + ": writing failed (" + cause(error) + "); the file was not written");
  }
  syncFile(temp_, path_);
}

void AtomicFile::publish() {
  renameFile(temp_, path_);
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace biped

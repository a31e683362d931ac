#include "biped/support/directory_lock.hpp"

#include "biped/support/atomic_file.hpp"
#include "biped/support/text_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>

namespace biped {

namespace {

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

std::string DirectoryLock::holderFile(const std::string& directory) {
  return (std::filesystem::path(directory) / ".biped-lock").string();
}

namespace {

// flock without EINTR; 0 or the errno.
int lockExclusively(int fd) {
  int rc;
  while ((rc = ::flock(fd, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }
  return rc == 0 ? 0 : errno;
}

std::string holderText(const std::string& holder_file) {
  std::string text = readTextFile(holder_file).value_or("");
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text.empty() ? std::string("holder unknown") : text;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& directory, const std::string& holder, const std::string& refusal)
    : holder_file_(holderFile(directory)) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  fd_ = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(directory + ": cannot open the directory to lock it: " + std::strerror(errno));
  int error = lockExclusively(fd_);
  if (error != 0 && error != EWOULDBLOCK) {
    // A network file system emulating flock with POSIX locks wants a descriptor open for
    // writing, which a directory cannot have: lock the holder file instead (there, deleting it
    // while a writer runs would let another in; it is never deleted in this mode).
    ::close(fd_);
    file_mode_ = true;
    fd_ = ::open(holder_file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(holder_file_ + ": cannot create the lock file: " + std::strerror(errno));
    error = lockExclusively(fd_);
  }
  if (error != 0) {
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw DirectoryInUseError(directory + " is in use by another writer (" + holderText(holder_file_) + "): " + refusal);
    std::cerr << "biped: warning: cannot lock " << directory << " (" << std::strerror(error)
              << "); make sure no other process writes to it\n";
    return;
  }
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const std::string text = holder + ", pid " + std::to_string(::getpid()) + " on " + host + " since " + utcNow() + "\n";
  // Only informative: the lock itself is held (a directory that is not writable fails later, by name).
  try {
    if (file_mode_) {
      if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, text.data(), text.size(), 0) < 0) {
      }
    } else {
      writeFileAtomically(holder_file_, text);
    }
  } catch (const std::exception&) {
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  std::error_code ignored;
  if (!file_mode_) std::filesystem::remove(holder_file_, ignored);
  ::close(fd_);  // releases the lock
}

}  // namespace biped

// One writer per output directory: an exclusive lock (flock) on the directory itself, held while
// a run or a sweep writes into it. A second `biped simulate` or `biped sweep` on the same
// directory is refused, naming the holder, instead of interleaving its files with the first's.
//
// The lock is on the directory's own descriptor, not on a lock file, so deleting a file cannot
// let a second writer in; the kernel drops it when the holder exits however it ends (SIGKILL
// included), so there is never a stale lock to remove. Who holds it is written, for messages
// only, to DIR/.biped-lock, which the holder removes when it is done. Another directory, a run's
// subdirectory included, is another lock. Where a directory cannot be locked (an NFS client
// emulates flock with POSIX locks, which need a descriptor open for writing) DIR/.biped-lock
// itself is locked and kept; without any lock the writer goes on with a warning.
#pragma once

#include <stdexcept>
#include <string>

namespace biped {

class DirectoryInUseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DirectoryLock {
 public:
  // Locks `directory` (created if missing) for `holder` ("biped simulate"). When another process
  // or another lock of this one holds it, throws DirectoryInUseError: "DIR is in use by
  // another writer (biped sweep, pid N on HOST since TIME): " + `refusal` (the consequence and
  // what to do instead).
  DirectoryLock(const std::string& directory, const std::string& holder, const std::string& refusal);
  ~DirectoryLock();  // removes DIR/.biped-lock and releases the lock
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  // The file naming the holder of a locked directory.
  static std::string holderFile(const std::string& directory);

 private:
  std::string holder_file_;
  int fd_ = -1;
  bool file_mode_ = false;  // the holder file is locked, the directory could not be
};

}  // namespace biped

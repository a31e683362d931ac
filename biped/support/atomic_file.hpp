// Output files written completely or not at all: into a temporary file beside the target, whose
// stream state is checked after the last write and the close, fsync'ed, then renamed over the
// target. A failure (a full disk, a file-size limit, a missing directory) throws naming the
// target and the cause, and leaves the previous file, if any, as it was; nothing half-written
// ever carries the target's name.
#pragma once

#include <fstream>
#include <string>

namespace biped {

class AtomicFile {
 public:
  // Opens "<path>.tmp.<pid>.<n>"; throws std::runtime_error naming `path` when it cannot.
  explicit AtomicFile(std::string path, std::ios::openmode mode = std::ios::out | std::ios::binary);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temporaryPath() const { return temp_; }
  // Flushes, checks, closes, fsyncs and renames over the target; throws naming it and the cause.
  void commit() {
    complete();
    publish();
  }
  // The two halves, for files that must appear together (a run's time series and summary): every
  // file completed (on disk, checked) before any is renamed.
  void complete();
  void publish();
  // For writers that produce the temporary file themselves (HDF5): fsync and rename it.
  static void commitFile(const std::string& temporary, const std::string& path);

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// The whole content at once.
void writeFileAtomically(const std::string& path, const std::string& content);

// A temporary name beside `path` for one writer ("<path>.tmp.<pid>.<n>").
std::string temporaryPathFor(const std::string& path);

}  // namespace biped

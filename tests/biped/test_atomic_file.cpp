// Output files written completely or not at all (biped/support/atomic_file.hpp).
#include "biped/support/atomic_file.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <unistd.h>

using namespace biped;
namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("biped_test_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::size_t filesIn(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("atomic files: the target is replaced only by a complete file, and nothing else is left") {
  const fs::path dir = scratch() / "replace";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string target = (dir / "summary.json").string();
  writeFileAtomically(target, "old\n");
  CHECK(readTextFile(target).value() == "old\n");
  {
    AtomicFile file(target);
    file.stream() << "new, half written";
    CHECK(fs::exists(file.temporaryPath()));
    CHECK(readTextFile(target).value() == "old\n");  // not yet replaced
  }  // abandoned (an exception on the way): the temporary goes, the old file stays
  CHECK(readTextFile(target).value() == "old\n");
  CHECK(filesIn(dir) == 1);
  {
    AtomicFile a(target), b((dir / "other.txt").string());
    a.stream() << "new\n";
    b.stream() << "beside it\n";
    a.complete();
    b.complete();
    CHECK(readTextFile(target).value() == "old\n");  // completed, not yet published
    a.publish();
    b.publish();
  }
  CHECK(readTextFile(target).value() == "new\n");
  CHECK(readTextFile((dir / "other.txt").string()).value() == "beside it\n");
  CHECK(filesIn(dir) == 2);
  fs::remove_all(dir);
}

TEST_CASE("atomic files: a file that cannot be written is an error naming it and the cause") {
  CHECK_THROWS_WITH(writeFileAtomically("/nonexistent/dir/x.csv", "x"),
                    Catch::Contains("/nonexistent/dir/x.csv: cannot write") && Catch::Contains("No such file or directory"));
  // /dev/full accepts the open and fails the write with ENOSPC, as a full disk does; a temporary
  // beside it cannot be made in /dev, so the write fails by name before that.
  CHECK_THROWS_WITH(writeFileAtomically("/dev/full/x", "x"), Catch::Contains("/dev/full/x: cannot write"));
}

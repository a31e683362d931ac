// The lock of an output directory (biped/support/directory_lock.hpp): one holder at a time, named
// to the one refused; a lock on the directory itself, so removing its holder file lets no one in;
// released, with the holder file, when the holder is done.
#include "biped/support/directory_lock.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <optional>

using namespace biped;

TEST_CASE("A locked directory refuses a second writer naming the first, until the first is done") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("biped_test_directory_lock_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string holder_file = DirectoryLock::holderFile(dir.string());
  {
    std::optional<DirectoryLock> first;
    first.emplace(dir.string(), "first writer", "the reason");
    CHECK(std::filesystem::is_directory(dir));  // created
    const std::string refusal = dir.string() + " is in use by another writer (first writer, pid " +
                                std::to_string(::getpid()) + " on ";
    CHECK_THROWS_AS(DirectoryLock(dir.string(), "second", "the reason"), DirectoryInUseError);
    CHECK_THROWS_WITH(DirectoryLock(dir.string(), "second", "the reason"),
                      Catch::StartsWith(refusal) && Catch::EndsWith("): the reason"));
    REQUIRE(std::filesystem::remove(holder_file));
    CHECK_THROWS_WITH(DirectoryLock(dir.string(), "second", "the reason"),
                      Catch::Contains("(holder unknown): the reason"));
    // Another directory, a subdirectory included, is another lock.
    CHECK_NOTHROW(DirectoryLock((dir / "run").string(), "inner", "the reason"));
    first.reset();
  }
  CHECK(!std::filesystem::exists(holder_file));
  {
    const DirectoryLock again(dir.string(), "third", "the reason");
    CHECK(std::filesystem::exists(holder_file));
  }
  std::filesystem::remove_all(dir);
}

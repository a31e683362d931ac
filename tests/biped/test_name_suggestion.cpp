// Unknown names are refused the same way everywhere (biped/support/name_suggestion.hpp): the valid
// names, and the nearest within two edits as "did you mean". The registries of gaits and
// controllers and the typed parameters use it; the command line's own use: test_cli_friction.cpp.
#include "biped/support/name_suggestion.hpp"
#include "biped/support/parameters.hpp"
#include "biped/support/registry.hpp"

#include <catch2/catch.hpp>

using namespace biped;

TEST_CASE("name suggestion: the nearest valid name within two edits, letter case ignored") {
  CHECK(nearestName("aplha", {"alpha", "beta"}) == std::optional<std::string>("alpha"));
  CHECK(nearestName("IABD", {"ctc", "iabc"}) == std::optional<std::string>("iabc"));
  CHECK(nearestName("--robto", {"--out", "--robot"}) == std::optional<std::string>("--robot"));
  CHECK_FALSE(nearestName("gamma", {"alpha", "beta"}).has_value());  // three edits from alpha
  CHECK_FALSE(nearestName("x", {}).has_value());
  // Of equally near names, the first listed.
  CHECK(nearestName("ab", {"abc", "abd"}) == std::optional<std::string>("abc"));
  CHECK(validNamesText("stedy", {"steady", "gather", "hold"}) == "steady, gather, hold; did you mean 'steady'?");
  CHECK(validNamesText("walk", {"steady", "gather", "hold"}) == "steady, gather, hold");
}

TEST_CASE("name suggestion: registries and parameters suggest the name meant") {
  Registry<int> registry("controller");
  for (const char* name : {"ctc", "iabc", "backstepping"})
    registry.add({name, "", {}, [](const ParameterSet&) { return std::make_unique<int>(0); }});
  CHECK_THROWS_WITH(registry.find("iabd"), "unknown controller 'iabd'; valid: ctc, iabc, backstepping; did you mean 'iabc'?");
  CHECK_THROWS_WITH(registry.find("pid"), "unknown controller 'pid'; valid: ctc, iabc, backstepping");

  const ParameterSpec mode = textParameter("mode", "walk", {"walk", "single-support"}, "what runs");
  CHECK_THROWS_WITH(resolveParameters({mode}, {{"mdoe", "walk"}}, "gait 'x'"),
                    "gait 'x': unknown parameter 'mdoe'; valid: mode; did you mean 'mode'?");
  CHECK_THROWS_WITH(resolveParameters({mode}, {{"mode", "wakl"}}, "gait 'x'"),
                    Catch::Contains("is not valid; valid: walk, single-support; did you mean 'walk'?"));
}

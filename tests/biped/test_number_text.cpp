// Numbers become text one way (biped/support/number_text.hpp, std::to_chars): the shortest text
// that reads back as the same double, in parameter defaults, echoed values, ranges and constant
// time expressions ("0.3", never "0.29999999999999999").
#include "biped/support/number_text.hpp"
#include "biped/support/parameters.hpp"
#include "biped/support/time_expression.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

using namespace biped;

TEST_CASE("shortestText is the shortest text that reads back as the same double") {
  CHECK(shortestText(0.3) == "0.3");
  CHECK(shortestText(0.1 + 0.2) == "0.30000000000000004");
  CHECK(shortestText(1e-7) == "1e-07");
  CHECK(shortestText(10000) == "10000");
  CHECK(shortestText(-0.0) == "-0");
  CHECK(shortestText(1.7976931348623157e308) == "1.7976931348623157e+308");
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (int k = 0; k < 10000; ++k) {
    std::uint64_t b = bits(rng);
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = shortestText(v);
    INFO(text);
    REQUIRE(std::strtod(text.c_str(), nullptr) == v);
    REQUIRE(text.size() <= 24u);
  }
}

TEST_CASE("Parameters echo defaults, overrides and ranges in the shortest text") {
  const std::vector<ParameterSpec> specs = {
      realParameter("step_length", 0.3, "m", "step length", 0.0, 1.5),
      realListParameter("gains", "0.1,0.2,0.7", "", "gains", 3, 0.0),
  };
  CHECK(specs[0].default_value == "0.3");
  const ParameterSet defaults = resolveParameters(specs, {}, "test");
  CHECK(defaults.asText().at("step_length") == "0.3");
  CHECK(defaults.asText().at("gains") == "0.1,0.2,0.7");
  const ParameterSet set = resolveParameters(specs, {{"step_length", "0.29999999999999999"}, {"gains", "1e-1,2e-1,7e-1"}}, "test");
  CHECK(set.asText().at("step_length") == "0.3");
  CHECK(set.asText().at("gains") == "0.1,0.2,0.7");
  CHECK_THROWS_WITH(resolveParameters(specs, {{"step_length", "2"}}, "test"), Catch::Contains("[0, 1.5]"));
  CHECK(TimeExpression(0.3).text() == "0.3");
}

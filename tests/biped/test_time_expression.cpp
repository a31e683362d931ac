// TimeExpression's copies: a thread's pool of released parsers makes copies cheap; these tests
// check that a reused parser evaluates its own text, to the bit, on any thread.
#include "biped/support/time_expression.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using biped::TimeExpression;

namespace {

const std::vector<std::string> kTexts = {"1.6*cos(t)", "4 + 2*sin(3*t)", "0.5*t*t - _pi*t", "exp(-t)*sin(_e*t)"};

std::vector<double> times() {
  std::vector<double> t;
  for (int i = 0; i <= 40; ++i) t.push_back(-1.0 + 0.137 * i);
  return t;
}

// Values and derivatives of `text` from a parser no pool has touched: a new thread's pool is empty.
std::vector<double> freshValues(const std::string& text) {
  std::vector<double> out;
  std::thread([&] {
    const TimeExpression e(text);
    for (double t : times()) {
      out.push_back(e(t));
      out.push_back(e.derivative(t));
    }
  }).join();
  return out;
}

std::vector<double> values(const TimeExpression& e) {
  std::vector<double> out;
  for (double t : times()) {
    out.push_back(e(t));
    out.push_back(e.derivative(t));
  }
  return out;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("copies of time expressions from the thread's pool evaluate like fresh parses, to the bit") {
  std::vector<std::vector<double>> fresh;
  for (const std::string& text : kTexts) fresh.push_back(freshValues(text));
  std::vector<TimeExpression> originals;
  for (const std::string& text : kTexts) originals.emplace_back(text);
  // Rounds of copies made and destroyed, so later rounds take the parsers earlier ones released,
  // in another order each round (text i+round).
  for (int round = 0; round < 5; ++round) {
    std::vector<TimeExpression> copies;
    for (std::size_t k = 0; k < kTexts.size(); ++k) {
      const std::size_t i = (k + static_cast<std::size_t>(round)) % kTexts.size();
      copies.push_back(originals[i]);
      copies.emplace_back(kTexts[i]);  // a new expression of a pooled text takes one too
    }
    for (std::size_t k = 0; k < kTexts.size(); ++k) {
      const std::size_t i = (k + static_cast<std::size_t>(round)) % kTexts.size();
      CAPTURE(round, kTexts[i]);
      CHECK(copies[2 * k].text() == kTexts[i]);
      CHECK(sameBits(values(copies[2 * k]), fresh[i]));
      CHECK(sameBits(values(copies[2 * k + 1]), fresh[i]));
    }
  }
}

TEST_CASE("a time expression assigned over another evaluates its new text") {
  TimeExpression a(kTexts[0]), b(kTexts[1]);
  const std::vector<double> expected = values(TimeExpression(kTexts[1]));
  a = b;  // copy over a parser: a's goes to the pool
  CHECK(a.text() == kTexts[1]);
  CHECK(sameBits(values(a), expected));
  TimeExpression c(kTexts[2]);
  c = std::move(a);
  CHECK(c.text() == kTexts[1]);
  CHECK(sameBits(values(c), expected));
  c = TimeExpression(2.5);  // a constant over a parser
  CHECK(c.isConstant());
  CHECK(c(7.0) == 2.5);
  c = b;
  CHECK(!c.isConstant());
  CHECK(sameBits(values(c), expected));
  // Pooled parsers do not let a bad text through, nor make a constant text variable.
  CHECK_THROWS_AS(TimeExpression("cos(x)"), std::invalid_argument);
  CHECK(TimeExpression("2*_pi").isConstant());
}

TEST_CASE("copies of one time expression on several threads at once are independent") {
  const TimeExpression original(kTexts[3]);
  const std::vector<double> expected = values(original);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (int k = 0; k < 50; ++k) {
        std::optional<TimeExpression> copy(original);  // copying reads only the original's text
        if (!sameBits(values(*copy), expected)) ++mismatches[static_cast<std::size_t>(w)];
        copy.reset();  // to this thread's pool, for the next round
      }
    });
  for (auto& t : threads) t.join();
  CHECK(mismatches == std::vector<int>(4, 0));
}

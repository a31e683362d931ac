// A scalar function of time given as text ("1.6*cos(t)"), evaluated by muParser; the constants
// _pi and _e are the doubles nearest pi and e.
//
// Robot files state uncertain masses and disturbances as expressions so that a user changes the
// robot without recompiling. Constant expressions are folded once at parse time, so a constant
// costs nothing per step; a time-dependent one is a bytecode evaluation (tens of ns).
// Not thread-safe, even const: an evaluation writes the parser's variable and stack. Evaluate a copy
// of your own (copies are independent; BipedDynamics holds its own copies of a shared robot's).
// Copies are cheap after the first: a thread keeps the parsers of the expressions it destroyed and
// a copy (or a new expression) of the same text takes one instead of parsing again.
#pragma once

#include <memory>
#include <string>

namespace biped {

class TimeExpression {
 public:
  TimeExpression();  // the constant 0
  explicit TimeExpression(double constant);
  // Throws std::invalid_argument with muParser's message when `text` does not parse or uses a
  // variable other than t.
  explicit TimeExpression(const std::string& text);

  TimeExpression(const TimeExpression& other);
  TimeExpression& operator=(const TimeExpression& other);
  TimeExpression(TimeExpression&&) noexcept;
  TimeExpression& operator=(TimeExpression&&) noexcept;
  ~TimeExpression();

  double operator()(double t_s) const;
  // d/dt at t_s: exactly 0 for a constant, else muParser's five-point central difference with
  // step kDerivativeStep_s (values at t_s +- 1 and 2 steps). Its error is about
  // (h/T)^4 / 30 |f| for an expression varying on the time scale T, plus a round-off of
  // 1.5 eps |f| / h: about 3e-13 |f| per second of T = 1 s (Table 1's 1.6*cos(t)).
  double derivative(double t_s) const;
  static constexpr double kDerivativeStep_s = 1e-3;
  bool isConstant() const { return parser_ == nullptr; }
  const std::string& text() const { return text_; }

  struct Parser;  // muParser and its variable t; opaque (time_expression.cpp)

 private:
  void releaseParser() noexcept;  // to the thread's pool, if it has one
  std::string text_;
  double constant_ = 0.0;
  std::unique_ptr<Parser> parser_;  // null for constants
};

}  // namespace biped

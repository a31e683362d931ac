// A scalar function of time given as text ("1.6*cos(t)"), evaluated by muParser.
//
// Robot files state uncertain masses and disturbances as expressions so that a user changes the
// robot without recompiling. Constant expressions are folded once at parse time, so a constant
// costs nothing per step; a time-dependent one is a bytecode evaluation (tens of ns).
// Not thread-safe: one instance per simulation (copies are independent).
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
  bool isConstant() const { return parser_ == nullptr; }
  const std::string& text() const { return text_; }

 private:
  struct Parser;
  std::string text_;
  double constant_ = 0.0;
  std::unique_ptr<Parser> parser_;  // null for constants
};

}  // namespace biped

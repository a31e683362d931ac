#include "biped/support/time_expression.hpp"

#include "biped/support/number_text.hpp"

#include <muParser.h>

#include <sstream>
#include <stdexcept>

namespace biped {

// The parser holds a pointer to `t`, so both live together on the heap and never move.
struct TimeExpression::Parser {
  mu::Parser parser;
  double t = 0.0;
};


TimeExpression::TimeExpression() : text_("0") {}

TimeExpression::TimeExpression(double constant) : text_(shortestText(constant)), constant_(constant) {}

TimeExpression::TimeExpression(const std::string& text) : text_(text) {
  auto p = std::make_unique<Parser>();
  try {
    p->parser.DefineVar("t", &p->t);
    // Debian's muParser 2.3 defines _pi as 3.141592653589 (13 digits) and _e likewise; angle
    // offsets such as "_pi" must be the double nearest pi, or a stance exchange and Simbody's
    // joint frames drift by 8e-13 rad per turn.
    p->parser.DefineConst("_pi", 3.14159265358979323846);
    p->parser.DefineConst("_e", 2.71828182845904523536);
    p->parser.SetExpr(text);
    // Parses, and rejects variables other than t (muParser reports them as unexpected tokens).
    p->parser.Eval();
    const auto used = p->parser.GetUsedVar();
    if (used.empty()) {
      constant_ = p->parser.Eval();
      return;  // constant: no parser kept
    }
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument("expression '" + text + "' does not parse: " + e.GetMsg() +
                                " (an expression of t in seconds, e.g. \"1.6*cos(t)\")");
  }
  parser_ = std::move(p);
}

TimeExpression::TimeExpression(const TimeExpression& other) : TimeExpression() { *this = other; }

TimeExpression& TimeExpression::operator=(const TimeExpression& other) {
  if (this == &other) return *this;
  if (other.parser_) {
    *this = TimeExpression(other.text_);
  } else {
    text_ = other.text_;
    constant_ = other.constant_;
    parser_.reset();
  }
  return *this;
}

TimeExpression::TimeExpression(TimeExpression&&) noexcept = default;
TimeExpression& TimeExpression::operator=(TimeExpression&&) noexcept = default;
TimeExpression::~TimeExpression() = default;

double TimeExpression::operator()(double t_s) const {
  if (!parser_) return constant_;
  parser_->t = t_s;
  return parser_->parser.Eval();
}

double TimeExpression::derivative(double t_s) const {
  if (!parser_) return 0.0;
  return parser_->parser.Diff(&parser_->t, t_s, kDerivativeStep_s);
}

}  // namespace biped

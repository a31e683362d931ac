#include "biped/support/time_expression.hpp"

#include "biped/support/number_text.hpp"

#include <muParser.h>

#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace biped {

// The parser holds a pointer to `t`, so both live together on the heap and never move.
struct TimeExpression::Parser {
  mu::Parser parser;
  double t = 0.0;
};

namespace {

using ParserPtr = std::unique_ptr<TimeExpression::Parser>;

// Parsing is nearly all that a copy costs (about 150 000 instructions for "1.6*cos(t)", against a
// few hundred for an evaluation), and a sweep gives each run's plant its own copies of the robot's
// expressions. So each thread keeps, by text, the parsers its expressions released, and a copy of
// the same text takes one: one parser with one text holds one bytecode, so a reused parser
// evaluates to the same bits as a new one. A pool belongs to one thread and a parser in use to one
// expression, which keeps copies independent (the header's promise).
class ParserPool {
 public:
  ParserPtr take(const std::string& text) {
    const auto it = free_.find(text);
    if (it == free_.end() || it->second.empty()) return nullptr;
    ParserPtr p = std::move(it->second.back());
    it->second.pop_back();
    --size_;
    return p;
  }
  void give(const std::string& text, ParserPtr p) {
    if (size_ >= kCapacity) return;  // a program holding many copies at once keeps no more
    free_[text].push_back(std::move(p));
    ++size_;
  }

 private:
  // More than one run's plant holds (a few expressions per link and joint); a parser is about
  // 6 kB (measured with mallinfo2), so 0.4 MB at most.
  static constexpr std::size_t kCapacity = 64;
  std::unordered_map<std::string, std::vector<ParserPtr>> free_;
  std::size_t size_ = 0;
};

// The thread's pool, made by the thread's first copy and deleted at its exit. A release never makes
// one: a parser released without a pool (after the exit, by a static expression destroyed late) is
// simply destroyed. The pointer and the flag are trivially destructible, so they stay readable
// until the thread's storage goes.
thread_local ParserPool* t_pool = nullptr;
thread_local bool t_pool_closed = false;

struct ParserPoolOwner {
  ~ParserPoolOwner() {
    delete t_pool;
    t_pool = nullptr;
    t_pool_closed = true;
  }
};

ParserPool* threadPool() {
  if (t_pool == nullptr && !t_pool_closed) {
    static thread_local ParserPoolOwner owner;
    t_pool = new ParserPool;
  }
  return t_pool;
}

ParserPtr newParser(const std::string& text) {
  auto p = std::make_unique<TimeExpression::Parser>();
  p->parser.DefineVar("t", &p->t);
  // Debian's muParser 2.3 defines _pi as 3.141592653589 (13 digits) and _e likewise; angle
  // offsets such as "_pi" must be the double nearest pi, or a stance exchange and Simbody's
  // joint frames drift by 8e-13 rad per turn.
  p->parser.DefineConst("_pi", 3.14159265358979323846);
  p->parser.DefineConst("_e", 2.71828182845904523536);
  p->parser.SetExpr(text);
  return p;
}

// A parser of a text already known to parse and to depend on t.
ParserPtr parserOf(const std::string& text) {
  if (ParserPool* pool = threadPool())
    if (ParserPtr p = pool->take(text)) return p;
  return newParser(text);
}

}  // namespace

TimeExpression::TimeExpression() : text_("0") {}

TimeExpression::TimeExpression(double constant) : text_(shortestText(constant)), constant_(constant) {}

TimeExpression::TimeExpression(const std::string& text) : text_(text) {
  if (ParserPool* pool = threadPool())
    if ((parser_ = pool->take(text))) return;  // a pooled text parsed and depends on t
  ParserPtr p;
  try {
    p = newParser(text);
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
  ParserPtr p = other.parser_ ? parserOf(other.text_) : nullptr;
  releaseParser();
  text_ = other.text_;
  constant_ = other.constant_;
  parser_ = std::move(p);
  return *this;
}

TimeExpression::TimeExpression(TimeExpression&&) noexcept = default;

TimeExpression& TimeExpression::operator=(TimeExpression&& other) noexcept {
  if (this == &other) return *this;
  releaseParser();
  text_ = std::move(other.text_);
  constant_ = other.constant_;
  parser_ = std::move(other.parser_);
  return *this;
}

TimeExpression::~TimeExpression() { releaseParser(); }

void TimeExpression::releaseParser() noexcept {
  if (!parser_) return;
  try {
    if (t_pool != nullptr) t_pool->give(text_, std::move(parser_));
  } catch (...) {
    // Out of memory for the pool's entry: the parser is destroyed instead.
  }
  parser_.reset();
}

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

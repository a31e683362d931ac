#include "biped/support/parameters.hpp"

#include "biped/support/name_suggestion.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace biped {

namespace {

std::string rangeText(const ParameterSpec& s) { return biped::rangeText(s.min, s.max); }

void refuseUndeclared(const std::vector<ParameterSpec>& specs, const std::map<std::string, std::string>& overrides,
                      const std::string& owner) {
  std::vector<std::string> declared;
  for (const auto& s : specs) declared.push_back(s.name);
  for (const auto& [key, value] : overrides)
    if (std::find(declared.begin(), declared.end(), key) == declared.end())
      throw ParameterError(owner + ": unknown parameter '" + key +
                           "'; valid: " + (declared.empty() ? "(none)" : validNamesText(key, declared)));
}

// `text` as the value of a Real or Integer parameter; `where` names the parameter and the text.
double parsedNumber(const ParameterSpec& s, const std::string& text, const std::string& where) {
  double v = 0;
  if (const std::string why = parseDecimal(text, v); !why.empty())
    throw ParameterError(where + " " + why + "; valid: " + rangeText(s));
  if (s.kind == ParameterSpec::Kind::Integer && v != std::floor(v)) throw ParameterError(where + " must be a whole number");
  if (v < s.min || v > s.max) throw ParameterError(where + " is out of range; valid: " + rangeText(s));
  return v;
}

bool parsedBoolean(const std::string& text, const std::string& where) {
  if (text != "true" && text != "false") throw ParameterError(where + " must be true or false");
  return text == "true";
}

void refuseUnlistedChoice(const ParameterSpec& s, const std::string& text, const std::string& where) {
  if (s.choices.empty() || std::find(s.choices.begin(), s.choices.end(), text) != s.choices.end()) return;
  throw ParameterError(where + " is not valid; valid: " + validNamesText(text, s.choices));
}

// Comma-separated numbers, optionally in brackets: "700,300" or "[700, 300]".
std::vector<double> parsedRealList(const ParameterSpec& s, const std::string& text, const std::string& where) {
  std::string body = text;
  if (!body.empty() && body.front() == '[') body.erase(0, 1);
  if (!body.empty() && body.back() == ']') body.pop_back();
  std::vector<double> values;
  std::stringstream ss(body);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    const std::string trimmed = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    double v = 0;
    if (const std::string why = parseDecimal(trimmed, v); !why.empty())
      throw ParameterError(where + ": '" + trimmed + "' " + why + "; valid: " + rangeText(s));
    if (v < s.min || v > s.max) throw ParameterError(where + ": " + trimmed + " is out of range; valid: " + rangeText(s));
    values.push_back(v);
  }
  if (values.empty() || (s.list_size >= 0 && static_cast<int>(values.size()) != s.list_size))
    throw ParameterError(where + " must be a list of " +
                         (s.list_size >= 0 ? std::to_string(s.list_size) : std::string("one or more")) +
                         " comma-separated numbers");
  return values;
}

// The canonical text of a list: the shortest text of each number, comma-separated without spaces.
std::string listText(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : ",") + shortestText(v);
  return text;
}

}  // namespace

ParameterSpec realParameter(std::string name, double default_value, std::string unit, std::string doc, double min,
                            double max) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = ParameterSpec::Kind::Real;
  s.default_value = shortestText(default_value);
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.min = min;
  s.max = max;
  return s;
}

ParameterSpec integerParameter(std::string name, long default_value, std::string doc, long min, long max) {
  ParameterSpec s = realParameter(std::move(name), static_cast<double>(default_value), "", std::move(doc),
                                  static_cast<double>(min), static_cast<double>(max));
  s.kind = ParameterSpec::Kind::Integer;
  s.default_value = std::to_string(default_value);
  return s;
}

ParameterSpec booleanParameter(std::string name, bool default_value, std::string doc) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = ParameterSpec::Kind::Boolean;
  s.default_value = default_value ? "true" : "false";
  s.doc = std::move(doc);
  return s;
}

ParameterSpec textParameter(std::string name, std::string default_value, std::vector<std::string> choices,
                            std::string doc) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = ParameterSpec::Kind::Text;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}

ParameterSpec realListParameter(std::string name, std::string default_value, std::string unit, std::string doc,
                                int list_size, double min, double max) {
  ParameterSpec s = realParameter(std::move(name), 0.0, std::move(unit), std::move(doc), min, max);
  s.kind = ParameterSpec::Kind::RealList;
  s.default_value = std::move(default_value);
  s.list_size = list_size;
  return s;
}

const ParameterSpec& ParameterSet::spec(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return s;
  throw ParameterError("no parameter '" + name + "' was declared");
}

double ParameterSet::real(const std::string& name) const {
  spec(name);
  return reals_.at(name);
}

long ParameterSet::integer(const std::string& name) const { return static_cast<long>(real(name)); }

bool ParameterSet::boolean(const std::string& name) const { return real(name) != 0.0; }

const std::string& ParameterSet::text(const std::string& name) const {
  spec(name);
  return text_.at(name);
}

const std::vector<double>& ParameterSet::realList(const std::string& name) const {
  spec(name);
  return lists_.at(name);
}

ParameterSet resolveParameters(const std::vector<ParameterSpec>& specs, const std::map<std::string, std::string>& overrides,
                               const std::string& owner) {
  refuseUndeclared(specs, overrides, owner);
  ParameterSet set;
  set.specs_ = specs;
  for (const auto& s : specs) {
    const auto it = overrides.find(s.name);
    const std::string text = it == overrides.end() ? s.default_value : it->second;
    const std::string where = owner + ": parameter '" + s.name + "' = '" + text + "'";
    switch (s.kind) {
      case ParameterSpec::Kind::Real:
      case ParameterSpec::Kind::Integer: {
        const double v = parsedNumber(s, text, where);
        set.reals_[s.name] = v;
        set.text_[s.name] = s.kind == ParameterSpec::Kind::Integer ? std::to_string(static_cast<long>(v)) : shortestText(v);
        break;
      }
      case ParameterSpec::Kind::Boolean:
        set.reals_[s.name] = parsedBoolean(text, where) ? 1.0 : 0.0;
        set.text_[s.name] = text;
        break;
      case ParameterSpec::Kind::Text:
        refuseUnlistedChoice(s, text, where);
        set.text_[s.name] = text;
        break;
      case ParameterSpec::Kind::RealList:
        set.lists_[s.name] = parsedRealList(s, text, where);
        set.text_[s.name] = listText(set.lists_[s.name]);
        break;
    }
  }
  return set;
}

std::string describeParameters(const std::vector<ParameterSpec>& specs, const std::string& indent) {
  std::ostringstream os;
  for (const auto& s : specs) {
    os << indent << s.name << " = " << s.default_value;
    if (!s.unit.empty()) os << " [" << s.unit << "]";
    if (s.kind == ParameterSpec::Kind::Real || s.kind == ParameterSpec::Kind::Integer ||
        s.kind == ParameterSpec::Kind::RealList)
      os << "  (valid: " << rangeText(s) << ")";
    if (!s.choices.empty()) {
      os << "  (valid:";
      for (const auto& c : s.choices) os << " " << c;
      os << ")";
    }
    os << "\n" << indent << "    " << s.doc << "\n";
  }
  return os.str();
}

std::pair<std::string, std::string> parseAssignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParameterError("'" + text + "' is not an assignment; write key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace biped

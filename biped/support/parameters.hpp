// Typed, documented parameters for things chosen by name (gaits, controllers): each declares its
// parameters with a default, a unit, a valid range and a sentence of documentation; users
// override them as text (`--set key=value`, or a TOML table) and get an error that names the
// key and says what is valid.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

struct ParameterSpec {
  enum class Kind { Real, Integer, Boolean, Text, RealList };
  std::string name;
  Kind kind = Kind::Real;
  std::string default_value;  // as text, parsed like an override
  std::string unit;           // SI unit, "" for dimensionless
  std::string doc;
  double min = -1e300;  // inclusive bounds for Real, Integer and every RealList entry
  double max = 1e300;
  std::vector<std::string> choices;  // Text: the valid values (empty: any)
  int list_size = -1;                // RealList: required length (-1: any non-empty)
};

ParameterSpec realParameter(std::string name, double default_value, std::string unit, std::string doc,
                            double min = -1e300, double max = 1e300);
ParameterSpec integerParameter(std::string name, long default_value, std::string doc, long min, long max);
ParameterSpec booleanParameter(std::string name, bool default_value, std::string doc);
ParameterSpec textParameter(std::string name, std::string default_value, std::vector<std::string> choices, std::string doc);
ParameterSpec realListParameter(std::string name, std::string default_value, std::string unit, std::string doc,
                                int list_size, double min = -1e300, double max = 1e300);

class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Resolved values: every declared parameter has one.
class ParameterSet {
 public:
  double real(const std::string& name) const;
  long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  const std::vector<double>& realList(const std::string& name) const;
  // name -> canonical text of the value, for echoing configurations with results.
  const std::map<std::string, std::string>& asText() const { return text_; }

 private:
  friend ParameterSet resolveParameters(const std::vector<ParameterSpec>&, const std::map<std::string, std::string>&,
                                        const std::string&);
  const ParameterSpec& spec(const std::string& name) const;
  std::vector<ParameterSpec> specs_;
  std::map<std::string, double> reals_;
  std::map<std::string, std::string> text_;
  std::map<std::string, std::vector<double>> lists_;
};

// `owner` names what the parameters belong to in messages ("gait 'steady'"). Unknown keys,
// unparsable or out-of-range values throw ParameterError.
ParameterSet resolveParameters(const std::vector<ParameterSpec>& specs, const std::map<std::string, std::string>& overrides,
                               const std::string& owner);

// "name (unit, default D, range [a, b]): doc" lines, for `biped list` and --help.
std::string describeParameters(const std::vector<ParameterSpec>& specs, const std::string& indent);

// Parses "key=value" (from --set); throws ParameterError naming the text.
std::pair<std::string, std::string> parseAssignment(const std::string& text);

}  // namespace biped

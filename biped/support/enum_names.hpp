// The names of an enum's values, listed once: every enum that is read from or written to text
// (files, --set, Python, summaries) declares one table of its values and names, and gets its
// text, its parser (with the one message form every reader gives: "mode 'x' is not valid;
// valid: walk, single-support") and the list of its choices for help texts and parameter specs
// from that table alone.
//
//   inline constexpr std::array<EnumName<PlantKind>, 2> kPlantKindNames{{{PlantKind::Simbody, "simbody"}, ...}};
//   std::string toString(PlantKind k) { return enumName(kPlantKindNames, k); }
//   PlantKind plantKindFromString(const std::string& t) { return parseEnum(kPlantKindNames, t, "plant"); }
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

template <class Enum, std::size_t N>
const char* enumName(const std::array<EnumName<Enum>, N>& names, Enum value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "?";  // only an enum value outside its own table: a programming error the tests catch
}

// "a, b, c", in the table's order.
template <class Enum, std::size_t N>
std::string enumChoiceList(const std::array<EnumName<Enum>, N>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + std::string(n.name);
  return list;
}

template <class Enum, std::size_t N>
std::vector<std::string> enumChoices(const std::array<EnumName<Enum>, N>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) out.emplace_back(n.name);
  return out;
}

// Throws std::invalid_argument "<what> '<text>' is not valid; valid: a, b, c".
template <class Enum, std::size_t N>
Enum parseEnum(const std::array<EnumName<Enum>, N>& names, const std::string& text, const std::string& what) {
  for (const auto& n : names)
    if (text == n.name) return n.value;
  throw std::invalid_argument(what + " '" + text + "' is not valid; valid: " + enumChoiceList(names));
}

}  // namespace biped

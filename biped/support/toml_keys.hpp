// The strict-key rule every TOML file of the project follows: a key the format does not know is
// an error (a typo must never fall back silently to a default), and the message lists the valid
// keys. Shared by the robot, gains and scenario readers, which add the file name and key path.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <set>
#include <string>

namespace biped {

struct UnknownKey {
  std::string key;
  std::string message;  // "unknown key; valid keys here: a, b, c"
};

inline std::optional<UnknownKey> findUnknownKey(const toml::table& table, const std::set<std::string>& allowed) {
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (allowed.count(key)) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    return UnknownKey{key, "unknown key; valid keys here: " + list};
  }
  return std::nullopt;
}

}  // namespace biped

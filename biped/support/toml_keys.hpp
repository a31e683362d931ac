// The strict-key rule on a raw toml::table, for the sweep reader (experiments/batch/sweep_file.cpp)
// until it moves onto the reading layer (biped/support/toml_reader.hpp, TomlTable::allowOnly);
// then this header goes. The message is the layer's (unknownKeyMessage), so both read alike.
#pragma once

#include "biped/support/toml_reader.hpp"

#include <toml++/toml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace biped {

struct UnknownKey {
  std::string key;
  std::string message;  // "unknown key; valid keys here: a, b, c[; did you mean 'b'?]"
};

inline std::optional<UnknownKey> findUnknownKey(const toml::table& table, const std::set<std::string>& allowed) {
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (!allowed.count(key))
      return UnknownKey{key, unknownKeyMessage(key, std::vector<std::string>(allowed.begin(), allowed.end()))};
  }
  return std::nullopt;
}

}  // namespace biped

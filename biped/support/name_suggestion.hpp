// Refusing an unknown name the same way everywhere (a key of a file, a scenario key, a controller,
// gait or parameter, a subcommand or an option): the valid names, and the nearest of them when
// the unknown one is probably a typing slip ("did you mean").
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace biped {

// The valid name within edit distance 2 of `name`, letter case ignored (the nearest; the first
// listed of equals), if any: what a "did you mean" names.
std::optional<std::string> nearestName(const std::string& name, const std::vector<std::string>& valid_names);

// "a, b, c" and, when one of them is nearest to `name`, "; did you mean 'b'?": the tail of every
// refusal of an unknown name.
std::string validNamesText(const std::string& name, const std::vector<std::string>& valid_names);

}  // namespace biped

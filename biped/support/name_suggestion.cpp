#include "biped/support/name_suggestion.hpp"

#include <algorithm>
#include <cctype>

namespace biped {
namespace {

// Beyond two edits a suggestion is more often another name than the one meant.
constexpr std::size_t kMaxSuggestionDistance = 2;

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Levenshtein distance: insertions, deletions and substitutions.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<std::string> nearestName(const std::string& name, const std::vector<std::string>& valid_names) {
  const std::string* nearest = nullptr;
  std::size_t nearest_distance = kMaxSuggestionDistance + 1;
  for (const std::string& valid : valid_names) {
    const std::size_t d = editDistance(lowercase(name), lowercase(valid));
    if (d < nearest_distance) nearest = &valid, nearest_distance = d;
  }
  if (!nearest) return std::nullopt;
  return *nearest;
}

std::string validNamesText(const std::string& name, const std::vector<std::string>& valid_names) {
  std::string list;
  for (const std::string& valid : valid_names) list += (list.empty() ? "" : ", ") + valid;
  const std::optional<std::string> nearest = nearestName(name, valid_names);
  return list + (nearest ? "; did you mean '" + *nearest + "'?" : "");
}

}  // namespace biped

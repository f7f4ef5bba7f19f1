#include "smplsynth/core/suggest.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the dynamic-programming table: row[j] = distance(a[0..i), b[0..j)).
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest_match(std::string_view word,
                                         std::span<const std::string> candidates) {
  const std::size_t budget = std::max<std::size_t>(1, word.size() / 3);
  std::optional<std::string> best;
  std::size_t best_distance = budget + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, std::span<const std::string> candidates) {
  const std::optional<std::string> close = closest_match(word, candidates);
  return close ? "did you mean '" + *close + "'?" : std::string();
}

std::string unknown_name(std::string_view kind, std::string_view name,
                         std::span<const std::string> known) {
  std::vector<std::string_view> listed;
  for (const std::string& candidate : known)
    if (!candidate.empty()) listed.push_back(candidate);
  std::string message = "unknown " + std::string(kind) + " '" + std::string(name) + "'; expected ";
  for (std::size_t i = 0; i < listed.size(); ++i)
    message.append(i == 0 ? "" : i + 1 == listed.size() ? " or " : ", ").append(listed[i]);
  if (const std::string suggestion = did_you_mean(name, known); !suggestion.empty())
    message.append("; ").append(suggestion);
  return message;
}

void fail_unknown_name(std::string_view field, std::string_view name,
                       std::span<const std::string> known) {
  fail(field, unknown_name("value", name, known));
}

}  // namespace smplsynth

// "Did you mean ...?" for mistyped names (subcommands, keys, joint names).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace smplsynth {

// Levenshtein distance between a and b (insertions, deletions, substitutions each cost 1).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, if it is close enough to be a plausible typo: at most a third
// of the word's length in edits (and at least 1). Ties go to the earliest candidate.
std::optional<std::string> closest_match(std::string_view word,
                                         std::span<const std::string> candidates);

}  // namespace smplsynth

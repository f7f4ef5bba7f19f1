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

// "did you mean 'b'?" for the candidate closest_match finds, or "" when none is close.
std::string did_you_mean(std::string_view word, std::span<const std::string> candidates);

// The one wording of a name that is not among the known ones, for every lookup (an enum's value,
// a preset, a split, a protocol, a shipped table, a joint, a key of a file):
//   "unknown KIND 'NAME'; expected a, b or c; did you mean 'b'?"
// The suggestion is there only when one is close; empty known names (an enum's "none") are not
// listed.
std::string unknown_name(std::string_view kind, std::string_view name,
                         std::span<const std::string> known);

}  // namespace smplsynth

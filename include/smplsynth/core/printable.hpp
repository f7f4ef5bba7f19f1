// Text from a file as an error message quotes it.
#pragma once

#include <string>
#include <string_view>

namespace smplsynth {

// `text` as a message quotes it: at most 80 bytes (then "..."), NUL, tab, LF and CR as \0, \t, \n
// and \r, and any other byte that is not printable ASCII as \xNN, so that a quoted line is never
// cut at a NUL, shows a stray CR that a terminal would hide, and cannot garble the terminal.
std::string printable(std::string_view text);

}  // namespace smplsynth

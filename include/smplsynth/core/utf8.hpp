// UTF-8 encoding and decoding of Unicode code points (pickled text, numpy '<U' arrays).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smplsynth {

// Appends the UTF-8 encoding of `code` (≤ 0x10FFFF).
void append_utf8(std::string& out, std::uint32_t code);

// The code points of UTF-8 `text`; nullopt when it is not well-formed UTF-8.
std::optional<std::vector<std::uint32_t>> decode_utf8(std::string_view text);

}  // namespace smplsynth

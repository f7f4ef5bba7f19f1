// Base64 (RFC 4648 §4, the standard alphabet, '=' padding): binary data inside text, as glTF's
// data URIs and the check report's viewer scripts carry it.
#pragma once

#include <cstddef>
#include <span>
#include <string>

namespace smplsynth::io {

// 4 characters for every 3 bytes (the last group padded with '='), no line breaks.
std::string base64(std::span<const std::byte> bytes);

}  // namespace smplsynth::io

// What the web pages with a three.js viewer share (check --report's 3D viewer, check_viewer.hpp;
// export --viewer's player, glb_player.hpp): the installed scripts, found like the default body
// and copied beside the page, and data as scripts, because a page opened from file:// may load
// scripts but not fetch files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

namespace smplsynth::cli {

// share/smplsynth/viewer (or $SMPLSYNTH_VIEWER) when it holds three.js; empty when it is not
// installed (smplsynth built without Debian's libjs-three), which callers report and go on.
std::filesystem::path installed_viewer();

// Copies `names` (files of installed_viewer()) from `from` into the folder `to`.
void copy_viewer_scripts(const std::filesystem::path& from, const std::filesystem::path& to,
                         std::span<const char* const> names);

// Writes a script that hands `value` to a page's script, whichever runs first:
// (window.GLOBAL = window.GLOBAL || []).push(VALUE);
void write_data_script(const std::filesystem::path& path, const std::string& global,
                       const nlohmann::ordered_json& value);

}  // namespace smplsynth::cli

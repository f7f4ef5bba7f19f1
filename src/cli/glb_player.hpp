// export --viewer: beside a written .glb, a page that plays it (docs/render.md, "Watching the
// animation"): NAME.html, NAME.glb.js (the file's bytes as base64, since a file:// page cannot
// fetch the .glb) and, once per folder, viewer/ with three.js and player.js.
#pragma once

#include <filesystem>
#include <string>

namespace smplsynth::cli {

// Copies the pages' scripts into FOLDER/viewer (once for all the pages of a folder); false, having
// written nothing, when they are not installed (installed_viewer()).
bool write_player_scripts(const std::filesystem::path& folder);

// Writes the page of `glb` (an existing .glb file) and its script beside it; returns the page.
std::filesystem::path write_glb_player(const std::filesystem::path& glb);

// The line that says why no page was written.
inline constexpr const char* kPlayerMissing =
    "no viewer page: three.js (Debian's libjs-three) was not installed when smplsynth was built "
    "(no share/smplsynth/viewer), so only the .glb files are written";

}  // namespace smplsynth::cli

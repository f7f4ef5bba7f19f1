#include "viewer_files.hpp"

#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::cli {

std::filesystem::path installed_viewer() {
  try {
    const std::filesystem::path dir =
        find_data_path("share/smplsynth/viewer", "SMPLSYNTH_VIEWER", "the 3D viewer", "");
    std::error_code error;
    return std::filesystem::is_regular_file(dir / "three.min.js", error) ? dir
                                                                         : std::filesystem::path();
  } catch (const Error&) {
    return {};
  }
}

void copy_viewer_scripts(const std::filesystem::path& from, const std::filesystem::path& to,
                         std::span<const char* const> names) {
  std::filesystem::create_directories(to);
  for (const char* name : names)
    io::write_file_atomically(to / name, io::read_file_bytes(from / name));
}

void write_data_script(const std::filesystem::path& path, const std::string& global,
                       const nlohmann::ordered_json& value) {
  const std::string text =
      "(window." + global + " = window." + global + " || []).push(" + value.dump() + ");\n";
  io::write_file_atomically(path, std::as_bytes(std::span(text)));
}

}  // namespace smplsynth::cli

#include "glb_player.hpp"

#include <array>
#include <span>

#include "smplsynth/io/base64.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/report_html.hpp"
#include "viewer_files.hpp"

namespace smplsynth::cli {
namespace {

// The installed scripts the page runs and the README that names their version and licence.
constexpr std::array<const char*, 5> kPlayerFiles{"three.min.js", "GLTFLoader.js",
                                                  "OrbitControls.js", "player.js", "README"};

// The page: a canvas over the whole window, the play/pause button and the keyframe's number;
// player.js (after three.js and the .glb's script) does the rest. `name` is the file's stem (a
// body's name: a parameter file's stem, a triplet's, a range draw's).
std::string player_page(const std::string& name) {
  const std::string html = io::html_escaped(name);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html +
         ".glb</title>\n<style>\n"
         "html, body { margin: 0; height: 100%; overflow: hidden; font: 14px sans-serif; }\n"
         "#player-canvas { display: block; width: 100%; height: 100%; }\n"
         "#player-bar { position: absolute; left: 12px; top: 10px; display: flex; gap: 12px;\n"
         "              align-items: center; }\n"
         "</style>\n</head>\n<body>\n<canvas id=\"player-canvas\"></canvas>\n"
         "<div id=\"player-bar\"><button id=\"player-play\" type=\"button\">pause</button>\n"
         "<span id=\"player-keyframe\">loading " +
         html +
         ".glb</span></div>\n"
         "<script src=\"viewer/three.min.js\"></script>\n"
         "<script src=\"viewer/GLTFLoader.js\"></script>\n"
         "<script src=\"viewer/OrbitControls.js\"></script>\n"
         "<script src=\"" +
         html +
         ".glb.js\"></script>\n"
         "<script src=\"viewer/player.js\"></script>\n</body>\n</html>\n";
}

}  // namespace

bool write_player_scripts(const std::filesystem::path& folder) {
  const std::filesystem::path scripts = installed_viewer();
  if (scripts.empty()) return false;
  copy_viewer_scripts(scripts, folder / "viewer", kPlayerFiles);
  return true;
}

std::filesystem::path write_glb_player(const std::filesystem::path& glb) {
  const std::filesystem::path folder = glb.parent_path();
  const std::string name = glb.stem().string();
  write_data_script(folder / (name + ".glb.js"), "smplsynthGlb",
                    {{"file", name + ".glb"}, {"glb", io::base64(io::read_file_bytes(glb))}});
  const std::string page = player_page(name);
  const std::filesystem::path path = folder / (name + ".html");
  io::write_file_atomically(path, std::as_bytes(std::span(page)));
  return path;
}

}  // namespace smplsynth::cli

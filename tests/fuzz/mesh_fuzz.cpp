// libFuzzer target: body::read_checked_mesh, the one reader of meshes a user brings (OBJ, PLY,
// OFF through the checked readers of src/io/*_reader.cpp, then the defect counts).
//
// Input: byte 0 picks the format ('o' OBJ, 'p' PLY, anything else OFF), the rest is the file.
// The readers take a path (the format comes from its extension), so the bytes go to a file of
// this process first. Contract under test (checked_mesh.hpp): any input either reads — with
// faces that index its vertices — or throws smplsynth::Error; nothing else may escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "smplsynth/body/checked_mesh.hpp"
#include "smplsynth/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* extension = data[0] == 'o' ? ".obj" : data[0] == 'p' ? ".ply" : ".off";
  const std::string path = "/tmp/smplsynth-mesh-fuzz-" + std::to_string(::getpid()) + extension;
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const smplsynth::body::CheckedMesh checked = smplsynth::body::read_checked_mesh(path);
    const auto& mesh = checked.mesh;
    if (mesh.faces.size() > 0 &&
        (mesh.faces.minCoeff() < 0 || mesh.faces.maxCoeff() >= mesh.vertices.rows()))
      std::abort();
  } catch (const smplsynth::Error&) {
  }
  return 0;
}

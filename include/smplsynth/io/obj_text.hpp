// Wavefront OBJ text of triangle meshes, made fast enough for datasets of tens of thousands of
// meshes: the face lines, the same for every mesh of one topology, are formatted once, and the
// coordinates are written in the shortest form that reads back as the same float32.
//
// (OpenMesh's OBJ writer, which reads and writes everything else, takes ~18 ms per SMPL mesh —
// slower than the Python generators smplsynth replaces; this takes ~1 ms. OpenMesh reads these
// files back in the tests.)
#pragma once
#include <cstdint>
#include <span>
#include <string>

namespace smplsynth::io {

// faces: F×3, 0-based → "f a b c\n" lines, 1-based.
std::string obj_face_lines(std::span<const std::int32_t> faces);

// Appends "v x y z\n" for each of the V vertices (V×3 floats, metres), then `face_lines`.
void append_obj(std::string& text, std::span<const float> vertices, std::string_view face_lines);

}  // namespace smplsynth::io

// Wavefront OBJ text of triangle meshes, made fast enough for datasets of tens of thousands of
// meshes: the face lines, the same for every mesh of one topology, are formatted once, and the
// coordinates are written in the shortest form that reads back as the same float32.
//
// (OpenMesh's OBJ writer, which writes every other mesh file, takes ~18 ms per SMPL mesh —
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

// The same with each coordinate (V×3 doubles, metres) as C's and Python's "%f" write it: fixed,
// six decimals, correctly rounded (ties to even), "-0.000000" for small negatives — the text of
// the NPT authors' generator, `'v %f %f %f\n' % (x, y, z)`.
void append_obj_fixed6(std::string& text, std::span<const double> vertices,
                       std::string_view face_lines);

}  // namespace smplsynth::io

// glTF 2.0 files of one triangle mesh, skinned and animated or static, written by a writer of our own (the
// JSON through nlohmann/json): `.gltf` (JSON with the binary buffer embedded as a base64 data
// URI, so that one file is the whole asset) or `.glb` (the binary container: a JSON chunk and a
// BIN chunk). The layout follows the Khronos glTF 2.0 specification; docs/render.md says what
// smplsynth puts in it. Symbols: V vertices, F faces, J joints (root included), B keyframes,
// T morph targets.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "smplsynth/core/matrix.hpp"

namespace smplsynth::io {

// The joints as a node hierarchy: node j is joint j.
struct GltfSkeleton {
  std::vector<std::string> names;     // J node names
  std::vector<int> parents;           // J; −1 for the root (joint 0 only), parents[j] < j
  RowMatrixXf translations;           // J×3, metres: each node's rest translation in its parent
  RowMatrixXf inverse_bind_matrices;  // J×16: 4×4 row-major (written column-major, as glTF
                                      // stores them), the inverse of each joint's world
                                      // transform in the bind pose; row 3 is (0, 0, 0, 1)
};

// One animation: every joint's rotation, the root's translation and the morph weights at B
// keyframes, interpolated linearly (quaternions by slerp). Keyframe 0 is also the nodes' own
// transform, so that a viewer that does not play the animation shows it.
struct GltfAnimation {
  std::string name;
  std::vector<float> times;       // B, seconds, strictly increasing
  RowMatrixXf rotations;          // B×4J: joint j's rotation in its parent at keyframe b in
                                  // columns 4j..4j+3, a unit quaternion (x, y, z, w)
  RowMatrixXf root_translations;  // B×3, metres: the root node's translation
  RowMatrixXf morph_weights;      // B×T: the morph targets' weights (0 columns without targets)
};

// A named per-vertex number, written as an application-specific attribute (float32 SCALAR).
struct GltfScalarAttribute {
  std::string name;           // starts with '_', as glTF requires (e.g. "_PART")
  std::vector<float> values;  // V
};

// A mesh whose skeleton has no joints is static: written without a skin or an animation, so its
// joints, weights, keyframes and morph targets are left empty (the check report's meshes).
struct GltfSkinnedMesh {
  std::string name;
  RowMatrixXf positions;                     // V×3, metres: the bind pose (POSITION)
  RowMatrixXf normals;                       // V×3 unit vectors (NORMAL); a static mesh may
                                             // have 0 rows for none (viewers compute them)
  FaceMatrix faces;                          // F×3 indices in [0, V), counter-clockwise = front
  RowMatrixX<std::uint8_t> colours;          // V×3 RGB (COLOR_0, opaque), or 0 rows for none
  std::vector<GltfScalarAttribute> scalars;  // custom attributes
  RowMatrixX<std::int32_t> joints;           // V×4 joint indices in [0, J) (JOINTS_0)
  RowMatrixXf weights;  // V×4, each row ≥ 0 summing to 1; an unused slot has weight 0 and
                        // joint 0 (WEIGHTS_0)
  std::vector<RowMatrixXf> morph_targets;       // T, each V×3, metres: displacements of POSITION,
                                                // applied before skinning, as glTF does
  std::vector<std::string> morph_target_names;  // T (mesh extras.targetNames), or empty
  GltfSkeleton skeleton;
  GltfAnimation animation;

  bool skinned() const { return !skeleton.parents.empty(); }
};

// Writes `mesh` as one scene: the J joint nodes (the root first), a node holding the mesh and
// its skin, and the animation (a static mesh: the node holding the mesh alone), in the container the extension names (io::export_format_of).
// JOINTS_0 is unsigned byte for J ≤ 256 (else unsigned short); the indices unsigned short for
// V ≤ 65535 (else unsigned int). Atomic. Throws Error naming the file
// for an extension other than .gltf or .glb and for arrays whose shapes disagree with the above.
void write_gltf(const std::filesystem::path& path, const GltfSkinnedMesh& mesh);

}  // namespace smplsynth::io

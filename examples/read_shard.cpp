// Reading a dataset made by `smplsynth generate` with the C++ API (docs/format.md).
//
//   read_shard DIR/dataset.h5 SPLIT [SAMPLE]     one file spanning every shard of the split
//   read_shard DIR/train/shard-00000.h5 [SAMPLE]  a single shard
//
// It prints what the file holds, then one triplet: the plan ids of its three meshes and, for each
// mesh, its bounding-box centre and height. With --shuffle-vertices the identity and target are
// stored in a permuted order; the example rebuilds their faces for that order, as a user of the
// stored meshes must.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/shard_reader.hpp"

namespace {

using smplsynth::dataset::Role;
using smplsynth::dataset::ShardReader;

// Faces for vertices stored in permuted order: stored vertex k is model vertex permutation[k],
// so model vertex m now sits at inverse[m], where inverse[permutation[k]] = k.
// faces: F×3 0-based in model order; permutation: V. Returns F×3 indexing the stored vertices.
std::vector<std::int32_t> faces_for_permutation(const std::vector<std::int32_t>& faces,
                                                const std::vector<std::int32_t>& permutation) {
  std::vector<std::int32_t> inverse(permutation.size());
  for (std::size_t k = 0; k < permutation.size(); ++k)
    inverse[static_cast<std::size_t>(permutation[k])] = static_cast<std::int32_t>(k);
  std::vector<std::int32_t> shuffled(faces.size());
  for (std::size_t c = 0; c < faces.size(); ++c)
    shuffled[c] = inverse[static_cast<std::size_t>(faces[c])];
  return shuffled;
}

// vertices: V×3 metres. Prints the bounding-box centre and the extent along y (SMPL's up axis).
void describe(const char* role, const std::vector<float>& vertices) {
  std::array<float, 3> low{vertices[0], vertices[1], vertices[2]}, high = low;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    low[k % 3] = std::min(low[k % 3], vertices[k]);
    high[k % 3] = std::max(high[k % 3], vertices[k]);
  }
  std::cout << "  " << role << ": centre (" << (low[0] + high[0]) / 2 << ", "
            << (low[1] + high[1]) / 2 << ", " << (low[2] + high[2]) / 2 << ") m, height "
            << high[1] - low[1] << " m\n";
}

// The plan's (identity id, pose id) of sample `row` in the group.
std::array<std::int32_t, 2> plan_ids(const ShardReader& reader, Role role, std::int64_t row) {
  const std::vector<std::int32_t> ids =
      smplsynth::io::to_c_order<std::int32_t>(reader.read(role, "index", row, 1), "index");
  return {ids[0], ids[1]};
}

int run(int argc, char** argv) {
  const bool is_index = argc > 2 && std::string(argv[1]).ends_with("dataset.h5");
  if (argc < 2 || argc > (is_index ? 4 : 3)) {
    std::cerr << "usage: read_shard DIR/dataset.h5 SPLIT [SAMPLE] | SHARD.h5 [SAMPLE]\n";
    return 2;
  }
  const ShardReader reader(argv[1], is_index ? argv[2] : "");
  const int sample_arg = is_index ? 3 : 2;
  const std::int64_t row = argc > sample_arg ? std::atoll(argv[sample_arg]) : 0;
  std::cout << reader.path().string() << ": split " << reader.split() << ", "
            << reader.num_samples() << " triplets of " << reader.vertex_count()
            << "-vertex meshes\n";
  if (row < 0 || row >= reader.num_samples()) {
    std::cerr << "read_shard: sample " << row << " is outside 0.." << reader.num_samples() - 1
              << "\n";
    return 1;
  }

  const auto identity = plan_ids(reader, Role::kIdentity, row);
  const auto pose = plan_ids(reader, Role::kPose, row);
  const auto target = plan_ids(reader, Role::kTarget, row);
  std::cout << "sample " << row << ": identity " << identity[0] << " in pose " << identity[1]
            << ", pose mesh " << pose[0] << " in pose " << pose[1] << ", target " << target[0]
            << " in pose " << target[1] << "\n";
  describe("identity", reader.vertices(Role::kIdentity, row));
  describe("pose    ", reader.vertices(Role::kPose, row));
  const std::vector<float> target_vertices = reader.vertices(Role::kTarget, row);
  describe("target  ", target_vertices);

  std::vector<std::int32_t> faces = reader.faces();
  if (reader.has(Role::kIdentity, "permutation")) {
    const std::vector<std::int32_t> permutation = smplsynth::io::to_c_order<std::int32_t>(
        reader.read(Role::kIdentity, "permutation", row, 1), "identity/permutation");
    faces = faces_for_permutation(faces, permutation);
    std::cout << "  stored shuffled: faces rebuilt for the identity/target order\n";
  }
  std::cout << "  " << faces.size() / 3 << " faces, first (" << faces[0] << ", " << faces[1] << ", "
            << faces[2] << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "read_shard: error: " << error.what() << "\n";
    return 1;
  }
}

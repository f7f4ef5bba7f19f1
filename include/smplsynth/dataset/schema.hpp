// The names of the shard format (docs/format.md), shared by its writer, reader and checker.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace smplsynth::dataset {

inline constexpr std::string_view kShardFormat = "smplsynth-shard";
inline constexpr std::int64_t kShardFormatVersion = 1;
inline constexpr std::string_view kIndexFormat = "smplsynth-dataset-index";
inline constexpr std::string_view kManifestFormat = "smplsynth-dataset";
inline constexpr std::int64_t kManifestFormatVersion = 1;
inline constexpr std::string_view kManifestName = "manifest.json";
inline constexpr std::string_view kIndexName = "dataset.h5";

// The three meshes of a triplet, in the order of their groups.
enum class Role { kIdentity = 0, kPose = 1, kTarget = 2 };
inline constexpr std::array<Role, 3> kRoles{Role::kIdentity, Role::kPose, Role::kTarget};
inline constexpr std::string_view role_name(Role role) {
  constexpr std::array<std::string_view, 3> names{"identity", "pose", "target"};
  return names[static_cast<int>(role)];
}
// Only the identity and pose groups carry the parameters and permutations that made them.
inline constexpr bool has_parameters(Role role) {
  return role != Role::kTarget;
}

// "train/shard-00000.h5": shard `index` of a split, relative to the dataset folder.
std::string shard_file_name(std::string_view split, std::int64_t index);

}  // namespace smplsynth::dataset

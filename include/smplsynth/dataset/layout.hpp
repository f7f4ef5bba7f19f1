// How a dataset is stored: the layout of its files and the compression of its HDF5 datasets,
// named as plans, manifests and the command line name them.
#pragma once

#include <array>
#include <string_view>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::dataset {

enum class Layout {
  kH5,       // "h5": HDF5 shards per split, joined by the index dataset.h5 (docs/format.md)
  kNptObj,   // "npt-obj": one OBJ per (identity, pose), id{i}_{p}.obj, as NPT's data is released
  kPlyTree,  // "ply-tree": one PLY per (identity, pose), toy_{i}_{p}.ply, as 3D-CoreNet's SMAL
             // loaders read them (mesh_tree.hpp)
};
// The layouts of one file per mesh (mesh_tree.hpp), rather than shards of triplets.
inline bool is_mesh_tree(Layout layout) { return layout != Layout::kH5; }
enum class Compression {
  kNone,  // "none"
  kGzip,  // "gzip": shuffle + deflate
};

inline constexpr std::array<NamedValue<Layout>, 3> kLayoutNames{
    {{Layout::kH5, "h5"}, {Layout::kNptObj, "npt-obj"}, {Layout::kPlyTree, "ply-tree"}}};
inline constexpr std::array<NamedValue<Compression>, 2> kCompressionNames{
    {{Compression::kNone, "none"}, {Compression::kGzip, "gzip"}}};

inline std::string_view to_string(Layout layout) { return name_of(kLayoutNames, layout); }
inline std::string_view to_string(Compression compression) {
  return name_of(kCompressionNames, compression);
}
// Error naming `field` for any other name, with the known ones and a suggestion.
inline Layout parse_layout(std::string_view name, std::string_view field) {
  return parse_named(kLayoutNames, name, field);
}
inline Compression parse_compression(std::string_view name, std::string_view field) {
  return parse_named(kCompressionNames, name, field);
}

}  // namespace smplsynth::dataset

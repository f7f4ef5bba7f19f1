#include "smplsynth/io/gltf_file.hpp"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <span>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/io/base64.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/mesh_file.hpp"

namespace smplsynth::io {
namespace {

using Json = nlohmann::ordered_json;

// glTF 2.0 §3.6.2 (accessors) and §3.6.1 (buffer views): component types and targets.
constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
// GLB (§4.4): the header's magic "glTF", version 2, and the chunk types "JSON" and "BIN\0".
constexpr std::uint32_t kGlbMagic = 0x46546C67, kGlbVersion = 2;
constexpr std::uint32_t kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

// The binary buffer and the accessors into it: one buffer view per accessor, each starting at a
// multiple of 4 bytes, so that every component is aligned (glTF requires it of vertex attributes).
class BufferBuilder {
 public:
  struct Layout {
    int component_type;
    const char* type;  // "SCALAR", "VEC3", "VEC4", "MAT4"
    std::int64_t count;
    std::optional<int> target;  // 34962 / 34963 for vertex data and indices
    bool normalized = false;
  };

  // Appends `bytes` and returns the index of the accessor that reads them as `layout`.
  int add(std::span<const std::byte> bytes, const Layout& layout) {
    Json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", bytes.size()}};
    if (layout.target) view["target"] = *layout.target;
    bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
    bytes_.resize((bytes_.size() + 3) / 4 * 4, std::byte{0});
    views_.push_back(view);
    Json accessor = {{"bufferView", views_.size() - 1},
                     {"componentType", layout.component_type},
                     {"count", layout.count},
                     {"type", layout.type}};
    if (layout.normalized) accessor["normalized"] = true;
    accessors_.push_back(accessor);
    return int(accessors_.size()) - 1;
  }

  // Float rows (rows × columns) as one accessor of `type`, with the per-component min and max
  // when `bounds` (glTF requires them of POSITION and of animation inputs).
  int add_floats(const RowMatrixXf& rows, const char* type, bool bounds,
                 std::optional<int> target = std::nullopt) {
    const int index = add(std::as_bytes(std::span(rows.data(), std::size_t(rows.size()))),
                          {kFloat, type, rows.rows(), target});
    if (bounds) {
      accessors_[index]["min"] = std::vector<float>(rows.cols());
      accessors_[index]["max"] = std::vector<float>(rows.cols());
      for (Eigen::Index c = 0; c < rows.cols(); ++c) {
        accessors_[index]["min"][c] = rows.col(c).minCoeff();
        accessors_[index]["max"][c] = rows.col(c).maxCoeff();
      }
    }
    return index;
  }

  const std::vector<std::byte>& bytes() const { return bytes_; }
  Json views() const { return views_; }
  Json accessors() const { return accessors_; }

 private:
  std::vector<std::byte> bytes_;
  Json views_ = Json::array();
  Json accessors_ = Json::array();
};

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& values) {
  return std::as_bytes(std::span(values));
}

// The V×4 joint indices as unsigned bytes (J ≤ 256) or shorts.
int add_joint_indices(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  const RowMatrixX<std::int32_t>& joints = mesh.joints;
  const std::vector<std::int32_t> all(joints.data(), joints.data() + joints.size());
  if (mesh.skeleton.parents.size() <= 256) {
    const std::vector<std::uint8_t> narrow(all.begin(), all.end());
    return buffer.add(bytes_of(narrow), {kUnsignedByte, "VEC4", joints.rows(), kArrayBuffer});
  }
  const std::vector<std::uint16_t> wide(all.begin(), all.end());
  return buffer.add(bytes_of(wide), {kUnsignedShort, "VEC4", joints.rows(), kArrayBuffer});
}

// The F×3 indices as unsigned shorts (V ≤ 65535) or ints.
int add_indices(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  const std::vector<std::int32_t> all(mesh.faces.data(), mesh.faces.data() + mesh.faces.size());
  const std::int64_t count = mesh.faces.size();
  if (mesh.positions.rows() <= 65535) {
    const std::vector<std::uint16_t> narrow(all.begin(), all.end());
    return buffer.add(bytes_of(narrow), {kUnsignedShort, "SCALAR", count, kElementArrayBuffer});
  }
  const std::vector<std::uint32_t> wide(all.begin(), all.end());
  return buffer.add(bytes_of(wide), {kUnsignedInt, "SCALAR", count, kElementArrayBuffer});
}

// RGB as opaque normalized unsigned-byte RGBA: 4 bytes a vertex keeps each one aligned.
int add_colours(BufferBuilder& buffer, const RowMatrixX<std::uint8_t>& colours) {
  std::vector<std::uint8_t> rgba(std::size_t(colours.rows()) * 4, 255);
  for (Eigen::Index v = 0; v < colours.rows(); ++v)
    for (int c = 0; c < 3; ++c)
      rgba[4 * v + c] = colours(v, c);
  const BufferBuilder::Layout layout{kUnsignedByte, "VEC4", colours.rows(), kArrayBuffer, true};
  return buffer.add(bytes_of(rgba), layout);
}

// The J×16 row-major matrices in glTF's column-major order.
int add_inverse_bind_matrices(BufferBuilder& buffer, const RowMatrixXf& matrices) {
  RowMatrixXf column_major(matrices.rows(), 16);
  for (Eigen::Index j = 0; j < matrices.rows(); ++j)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        column_major(j, 4 * c + r) = matrices(j, 4 * r + c);
  return buffer.add_floats(column_major, "MAT4", false);
}

Json primitive(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  Json attributes = {{"POSITION", buffer.add_floats(mesh.positions, "VEC3", true, kArrayBuffer)}};
  if (mesh.normals.rows() > 0)
    attributes["NORMAL"] = buffer.add_floats(mesh.normals, "VEC3", false, kArrayBuffer);
  if (mesh.skinned()) {
    attributes["JOINTS_0"] = add_joint_indices(buffer, mesh);
    attributes["WEIGHTS_0"] = buffer.add_floats(mesh.weights, "VEC4", false, kArrayBuffer);
  }
  if (mesh.colours.rows() > 0) attributes["COLOR_0"] = add_colours(buffer, mesh.colours);
  for (const GltfScalarAttribute& scalar : mesh.scalars)
    attributes[scalar.name] = buffer.add_floats(
        Eigen::Map<const RowMatrixXf>(scalar.values.data(), Eigen::Index(scalar.values.size()), 1),
        "SCALAR", false, kArrayBuffer);
  Json result = {
      {"attributes", attributes}, {"indices", add_indices(buffer, mesh)}, {"mode", kTriangles}};
  if (!mesh.morph_targets.empty()) {
    result["targets"] = Json::array();
    for (const RowMatrixXf& target : mesh.morph_targets)
      result["targets"].push_back(
          {{"POSITION", buffer.add_floats(target, "VEC3", true, kArrayBuffer)}});
  }
  return result;
}

Json mesh_json(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  Json result = {{"name", mesh.name}, {"primitives", Json::array({primitive(buffer, mesh)})}};
  if (!mesh.morph_targets.empty()) {
    const RowMatrixXf& weights = mesh.animation.morph_weights;
    result["weights"] = std::vector<float>(weights.data(), weights.data() + weights.cols());
    if (!mesh.morph_target_names.empty())
      result["extras"] = {{"targetNames", mesh.morph_target_names}};
  }
  return result;
}

std::vector<float> quaternion(const RowMatrixXf& rotations, Eigen::Index frame, int joint) {
  const float* q = rotations.row(frame).data() + 4 * joint;
  return {q[0], q[1], q[2], q[3]};
}

// Nodes 0..J−1 are the joints, posed as keyframe 0; node J holds the mesh and its skin (at the
// scene's root, untransformed: glTF ignores a skinned mesh node's own transform).
Json nodes_json(const GltfSkinnedMesh& mesh) {
  const GltfSkeleton& skeleton = mesh.skeleton;
  const GltfAnimation& animation = mesh.animation;
  const int J = int(skeleton.parents.size());
  Json nodes = Json::array();
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3f t = j == 0 ? Eigen::Vector3f(animation.root_translations.row(0))
                                     : Eigen::Vector3f(skeleton.translations.row(j));
    nodes.push_back({{"name", skeleton.names[j]},
                     {"translation", {t.x(), t.y(), t.z()}},
                     {"rotation", quaternion(animation.rotations, 0, j)}});
  }
  for (int j = 1; j < J; ++j)
    nodes[skeleton.parents[j]]["children"].push_back(j);
  nodes.push_back({{"name", mesh.name}, {"mesh", 0}, {"skin", 0}});
  return nodes;
}

// One sampler and channel per animated property: each joint's rotation, the root's
// translation, and the mesh node's morph weights.
Json animation_json(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  const GltfAnimation& animation = mesh.animation;
  const Eigen::Index B = Eigen::Index(animation.times.size());
  const int J = int(mesh.skeleton.parents.size());
  const int times = buffer.add_floats(Eigen::Map<const RowMatrixXf>(animation.times.data(), B, 1),
                                      "SCALAR", true);
  Json samplers = Json::array(), channels = Json::array();
  auto animate = [&](int node, const char* path, int output) {
    samplers.push_back({{"input", times}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  for (int j = 0; j < J; ++j)
    animate(
        j, "rotation",
        buffer.add_floats(RowMatrixXf(animation.rotations.middleCols(4 * j, 4)), "VEC4", false));
  animate(0, "translation", buffer.add_floats(animation.root_translations, "VEC3", false));
  if (!mesh.morph_targets.empty()) {
    const RowMatrixXf& weights = animation.morph_weights;  // B×T, read frame by frame
    animate(J, "weights",
            buffer.add_floats(Eigen::Map<const RowMatrixXf>(weights.data(), weights.size(), 1),
                              "SCALAR", false));
  }
  return {{"name", animation.name}, {"samplers", samplers}, {"channels", channels}};
}

Json asset_json() {
  return {{"version", "2.0"}, {"generator", std::string(generator_name())}};
}

// A static mesh's document: one node holding the mesh, nothing animated.
Json static_document(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  Json meshes = Json::array({mesh_json(buffer, mesh)});
  return {{"asset", asset_json()},
          {"scene", 0},
          {"scenes", Json::array({{{"nodes", {0}}}})},
          {"nodes", Json::array({{{"name", mesh.name}, {"mesh", 0}}})},
          {"meshes", meshes},
          {"accessors", buffer.accessors()},
          {"bufferViews", buffer.views()}};
}

// The document without its buffer's location (the container adds it).
Json document(BufferBuilder& buffer, const GltfSkinnedMesh& mesh) {
  if (!mesh.skinned()) return static_document(buffer, mesh);
  const int J = int(mesh.skeleton.parents.size());
  std::vector<int> joint_nodes(J);
  for (int j = 0; j < J; ++j)
    joint_nodes[j] = j;
  Json meshes = Json::array({mesh_json(buffer, mesh)});
  Json skin = {{"inverseBindMatrices",
                add_inverse_bind_matrices(buffer, mesh.skeleton.inverse_bind_matrices)},
               {"skeleton", 0},
               {"joints", joint_nodes}};
  Json animations = Json::array({animation_json(buffer, mesh)});
  return {{"asset", asset_json()},
          {"scene", 0},
          {"scenes", Json::array({{{"nodes", {0, J}}}})},
          {"nodes", nodes_json(mesh)},
          {"meshes", meshes},
          {"skins", Json::array({skin})},
          {"animations", animations},
          {"accessors", buffer.accessors()},
          {"bufferViews", buffer.views()}};
}

void append_u32(std::vector<std::byte>& out, std::uint32_t value) {
  for (int k = 0; k < 4; ++k)
    out.push_back(std::byte((value >> (8 * k)) & 0xFF));  // little-endian
}

// GLB: the 12-byte header, the JSON chunk padded with spaces and the BIN chunk padded with
// zeros, each to a multiple of 4 bytes.
std::vector<std::byte> glb_bytes(std::string json, std::vector<std::byte> binary) {
  json.resize((json.size() + 3) / 4 * 4, ' ');
  binary.resize((binary.size() + 3) / 4 * 4, std::byte{0});
  std::vector<std::byte> out;
  append_u32(out, kGlbMagic);
  append_u32(out, kGlbVersion);
  append_u32(out, std::uint32_t(12 + 8 + json.size() + 8 + binary.size()));
  append_u32(out, std::uint32_t(json.size()));
  append_u32(out, kJsonChunk);
  const auto text = std::as_bytes(std::span(json));
  out.insert(out.end(), text.begin(), text.end());
  append_u32(out, std::uint32_t(binary.size()));
  append_u32(out, kBinChunk);
  out.insert(out.end(), binary.begin(), binary.end());
  return out;
}

void require_rows(const std::filesystem::path& path, std::string_view what, Eigen::Index rows,
                  Eigen::Index columns, Eigen::Index expected_rows, Eigen::Index expected_columns) {
  if (rows != expected_rows || columns != expected_columns)
    fail(path.string(), std::string(what) + ": expected " + std::to_string(expected_rows) + "×" +
                            std::to_string(expected_columns) + ", got " + std::to_string(rows) +
                            "×" + std::to_string(columns));
}

// What a static mesh (no joints) must leave empty: everything that skins or animates it.
void check_static(const std::filesystem::path& path, const GltfSkinnedMesh& mesh) {
  if (mesh.joints.size() > 0 || mesh.weights.size() > 0 || !mesh.animation.times.empty() ||
      !mesh.morph_targets.empty())
    fail(path.string(), "a mesh without joints is static: expected no joint indices, weights, "
                        "keyframes or morph targets");
}

void check_shapes(const std::filesystem::path& path, const GltfSkinnedMesh& mesh) {
  const Eigen::Index V = mesh.positions.rows(), J = Eigen::Index(mesh.skeleton.parents.size());
  const Eigen::Index B = Eigen::Index(mesh.animation.times.size());
  const Eigen::Index T = Eigen::Index(mesh.morph_targets.size());
  require_rows(path, "positions", V, mesh.positions.cols(), V, 3);
  if (mesh.normals.rows() > 0 || mesh.skinned())
    require_rows(path, "normals", mesh.normals.rows(), mesh.normals.cols(), V, 3);
  if (mesh.colours.rows() > 0)
    require_rows(path, "colours", mesh.colours.rows(), mesh.colours.cols(), V, 3);
  for (const GltfScalarAttribute& scalar : mesh.scalars)
    require_rows(path, scalar.name, Eigen::Index(scalar.values.size()), 1, V, 1);
  if (!mesh.skinned()) return check_static(path, mesh);
  require_rows(path, "joints", mesh.joints.rows(), mesh.joints.cols(), V, 4);
  require_rows(path, "weights", mesh.weights.rows(), mesh.weights.cols(), V, 4);
  for (const RowMatrixXf& target : mesh.morph_targets)
    require_rows(path, "morph_targets", target.rows(), target.cols(), V, 3);
  const GltfSkeleton& skeleton = mesh.skeleton;
  require_rows(path, "names", Eigen::Index(skeleton.names.size()), 1, J, 1);
  require_rows(path, "translations", skeleton.translations.rows(), skeleton.translations.cols(), J,
               3);
  require_rows(path, "inverse_bind_matrices", skeleton.inverse_bind_matrices.rows(),
               skeleton.inverse_bind_matrices.cols(), J, 16);
  const GltfAnimation& animation = mesh.animation;
  if (B < 1) fail(path.string(), "times: expected at least one keyframe");
  require_rows(path, "rotations", animation.rotations.rows(), animation.rotations.cols(), B, 4 * J);
  require_rows(path, "root_translations", animation.root_translations.rows(),
               animation.root_translations.cols(), B, 3);
  if (T > 0)
    require_rows(path, "morph_weights", animation.morph_weights.rows(),
                 animation.morph_weights.cols(), B, T);
  if (J < 1 || skeleton.parents[0] != -1) fail(path.string(), "parents: expected the root first");
  for (Eigen::Index j = 1; j < J; ++j)
    if (skeleton.parents[j] < 0 || skeleton.parents[j] >= j)
      fail(path.string(), "parents: joint " + std::to_string(j) + " has parent " +
                              std::to_string(skeleton.parents[j]) + ", expected one in [0, " +
                              std::to_string(j) + ")");
}

}  // namespace

void write_gltf(const std::filesystem::path& path, const GltfSkinnedMesh& mesh) {
  const std::optional<ExportFormat> format = export_format_of(path);
  if (!format || !is_gltf(*format)) fail(path.string(), "expected a .gltf or .glb file name");
  check_shapes(path, mesh);
  BufferBuilder buffer;
  Json json = document(buffer, mesh);
  Json described = {{"byteLength", buffer.bytes().size()}};
  if (*format == ExportFormat::kGltf) {
    described["uri"] = "data:application/octet-stream;base64," + base64(buffer.bytes());
    json["buffers"] = Json::array({described});
    const std::string text = json.dump();
    write_file_atomically(path, std::as_bytes(std::span(text)));
  } else {
    json["buffers"] = Json::array({described});
    write_file_atomically(path, glb_bytes(json.dump(), buffer.bytes()));
  }
}

}  // namespace smplsynth::io

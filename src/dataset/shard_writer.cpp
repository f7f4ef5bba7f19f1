#include "smplsynth/dataset/shard_writer.hpp"

#include <algorithm>
#include <optional>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/hdf5.hpp"

namespace smplsynth::dataset {
namespace {

using io::DType;
namespace h5 = io::hdf5;

// Every table used, each after a comment line naming it and the poses it supplies.
std::string ranges_text(const Plan& plan) {
  std::string text;
  for (const PoseSource& source : plan.pose_sources) {
    text += "# smplsynth: " + source.name + ", poses " + std::to_string(source.first_pose) + "-" +
            std::to_string(source.first_pose + source.count - 1) + "\n";
    if (source.motion)
      for (const ranges::MotionFile& file : source.motion->files)
        text += "# smplsynth: motion file " + file.path.string() + ", SHA-256 " + file.sha256 +
                ", " + std::to_string(file.frames_taken) + " of " + std::to_string(file.frames) +
                " frames\n";
    text += source.text;
    if (!text.empty() && text.back() != '\n') text += '\n';
    for (const JoinedTable& joined : source.joined) {
      text += "# smplsynth: joined with " + joined.name + "\n" + joined.text;
      if (text.back() != '\n') text += '\n';
    }
  }
  return text;
}

// The datasets of one group, created empty with one sample per chunk.
struct GroupDatasets {
  std::optional<h5::Dataset> vertices, joints, index, betas, pose, permutation;
};

h5::Dataset per_sample(h5::Group& group, std::string_view name, DType dtype,
                       std::vector<std::int64_t> shape, int deflate_level) {
  std::vector<std::int64_t> chunk = shape;
  chunk[0] = 1;
  if (shape[0] == 0) return group.create_dataset(name, dtype, shape, {});
  return group.create_dataset(name, dtype, shape,
                              {.chunk = std::move(chunk), .deflate_level = deflate_level});
}

}  // namespace

std::vector<ShardSpan> plan_shards(const Plan& plan) {
  std::vector<ShardSpan> spans;
  for (const SplitPlan& split : plan.splits) {
    for (std::int64_t first = 0, index = 0; first < split.triplets;
         first += plan.shard_size, ++index) {
      const std::int64_t count = std::min(plan.shard_size, split.triplets - first);
      spans.push_back({&split, index, first, count, shard_file_name(split.name, index)});
    }
  }
  return spans;
}

struct ShardWriter::State {
  std::filesystem::path path, partial;
  ShardSpan span;
  std::optional<h5::File> file;
  std::array<GroupDatasets, 3> groups;
  bool committed = false;
};

ShardWriter::ShardWriter(const std::filesystem::path& path, const Plan& plan, const ShardSpan& span,
                         const SampleMaker& maker, const FaceMatrix& faces)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  s.partial = path;
  s.partial += ".partial";
  s.span = span;
  s.file = h5::File::create(s.partial);
  const std::int64_t N = span.count, V = maker.vertex_count(), J = maker.joint_count(),
                     B = maker.beta_count();
  const int level = plan.compression == Compression::kGzip ? 4 : 0;

  // 1. Root attributes: what this file is and the plan that made it.
  h5::Group root = s.file->root();
  root.set_attribute("format", kShardFormat);
  root.set_attribute("format_version", kShardFormatVersion);
  root.set_attribute("generator", generator_name());
  root.set_attribute("seed", static_cast<std::int64_t>(plan.seed));
  root.set_attribute("split", span.split->name);
  root.set_attribute("shard_index", span.index);
  root.set_attribute("first_sample", span.first_sample);
  root.set_attribute("num_samples", N);
  root.set_attribute("model_sha256", plan.model_sha256);
  root.set_attribute("ranges", ranges_text(plan));
  root.set_attribute("command", plan.command);
  root.set_attribute("plan", plan_json(plan, ListedTriplets::kByDigest));

  // 2. The topology, 0-based, in model vertex order.
  const std::vector<std::int64_t> face_shape{faces.rows(), 3};
  std::vector<std::int32_t> face_values(static_cast<std::size_t>(faces.size()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      face_values[static_cast<std::size_t>(3 * f + c)] = faces(f, c);
  root.create_dataset("faces", DType::kInt32, face_shape).write_rows(0, std::span(face_values));

  // 3. The three groups' datasets, empty.
  for (const Role role : kRoles) {
    h5::Group group = root.create_group(role_name(role));
    GroupDatasets& d = s.groups[static_cast<int>(role)];
    d.vertices = per_sample(group, "vertices", DType::kFloat32, {N, V, 3}, level);
    if (role == Role::kPose && plan.pose_noise > 0)
      d.vertices->set_attribute("noise_sigma", plan.pose_noise);
    d.joints = per_sample(group, "joints", DType::kFloat32, {N, J, 3}, level);
    d.index = per_sample(group, "index", DType::kInt32, {N, 2}, level);
    if (!has_parameters(role)) continue;
    d.betas = per_sample(group, "betas", DType::kFloat32, {N, B}, level);
    d.pose = per_sample(group, "pose", DType::kFloat32, {N, 3 * J}, level);
    if (plan.shuffle_vertices)
      d.permutation = per_sample(group, "permutation", DType::kInt32, {N, V}, level);
  }
  if (plan.pose_noise > 0) root.set_attribute("pose_noise_sigma", plan.pose_noise);
}

ShardWriter::~ShardWriter() {
  if (!state_ || state_->committed) return;
  state_->groups = {};
  state_->file.reset();
  std::error_code ignored;
  std::filesystem::remove(state_->partial, ignored);
}

void ShardWriter::write(const SampleBlock& block) {
  State& s = *state_;
  const std::int64_t row = block.first - s.span.first_sample;
  SMPLSYNTH_CHECK(row >= 0 && row + block.count <= s.span.count);
  for (const Role role : kRoles) {
    GroupDatasets& d = s.groups[static_cast<int>(role)];
    const SampleBlock::Meshes& meshes = block[role];
    d.vertices->write_rows(row, std::span(meshes.vertices));
    d.joints->write_rows(row, std::span(meshes.joints));
    d.index->write_rows(row, std::span(meshes.index));
    if (d.betas) d.betas->write_rows(row, std::span(meshes.betas));
    if (d.pose) d.pose->write_rows(row, std::span(meshes.pose));
    if (d.permutation) d.permutation->write_rows(row, std::span(meshes.permutation));
  }
}

void ShardWriter::close() {
  State& s = *state_;
  if (!s.file) return;
  s.groups = {};
  s.file->close();
  s.file.reset();
}

std::string ShardWriter::commit() {
  State& s = *state_;
  close();
  // The digest is taken of the finished bytes before they get their final name.
  std::string digest = sha256_file(s.partial);
  io::publish_file(s.partial, s.path);
  s.committed = true;
  return digest;
}

}  // namespace smplsynth::dataset

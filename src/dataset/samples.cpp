#include "smplsynth/dataset/samples.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/smal_data.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/matrix.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/ranges/motion_file.hpp"
#include "smplsynth/ranges/plausibility.hpp"
#include "smplsynth/ranges/released_sampler.hpp"
#include "smplsynth/ranges/sampler.hpp"

namespace smplsynth::dataset {
struct SampleMaker::State {
  const Plan& plan;
  body::ForwardPass pass;
  int V, J, K;  // vertices, joints, betas per identity
  int P = 0;    // pose parameters: 3J
  std::vector<std::int64_t> redrawn;  // per pose source
  RowMatrixXf betas;  // identities×K: every identity's betas
  RowMatrixXf poses;  // poses×3J: every pose
  // Scratch of one call: the 3·count bodies (identity meshes, pose meshes, targets).
  RowMatrixXf batch_betas, batch_poses;
  body::BodyBatch bodies;
  std::vector<TripletDraw> triplets;
  std::vector<std::array<std::int64_t, 2>> body_ids;  // per body row: (identity, pose)
  // The NPT authors' streams (Streams::kNptReleased): their doubles and forward pass; betas and
  // poses above are these rounded to float.
  std::optional<body::ReferenceModel> reference;
  RowMatrixXd betas64, poses64;
};

namespace {

// The float64 arrays of the plan's model: re-read from its file, whose float64 values a float32
// Model has rounded, or widened from the built-in default body (float32 to begin with).
body::ReferenceModel reference_model_for(const Plan& plan, const body::Model& model) {
  return plan.model_name.empty() ? body::reference_model_of(model)
                                 : body::load_reference_model(model.source());
}

// The frames of a motion source for the model's joints (count×3J), read again from its files: a
// file whose bytes or frames are not those the plan recorded is an error naming it.
RowMatrixXf motion_poses(const PoseSource& source, const body::Model& model) {
  ranges::MotionPoses read = ranges::read_motion_poses(ranges::parse_motion_spec(source.name),
                                                       model.arrays().joint_names);
  const std::vector<ranges::MotionFile>& planned = source.motion->files;
  for (std::size_t f = 0; f < std::max(planned.size(), read.files.size()); ++f) {
    const ranges::MotionFile* now = f < read.files.size() ? &read.files[f] : nullptr;
    const ranges::MotionFile* then = f < planned.size() ? &planned[f] : nullptr;
    if (!now || !then || now->path != then->path)
      fail(source.name, "its files are not those of the plan (" +
                            (then ? then->path.string() : std::string("none")) + " planned, " +
                            (now ? now->path.string() : std::string("none")) + " found)");
    if (now->sha256 != then->sha256)
      fail(now->path.string(), "changed since the dataset was planned (SHA-256 " + now->sha256 +
                                   ", planned " + then->sha256 + ")");
  }
  if (read.poses.rows() != source.count)
    fail(source.name, "gives " + std::to_string(read.poses.rows()) + " frames, the plan " +
                          std::to_string(source.count));
  return std::move(read.poses);
}

// The toys of SMAL's data file `plan.smal_data`, read again: a file whose bytes are not those the
// plan recorded is an error naming it.
body::AnimalIdentities planned_smal_data(const Plan& plan) {
  const std::vector<std::byte> bytes = io::read_file_bytes(plan.smal_data);
  if (const std::string digest = sha256_hex(bytes); digest != plan.smal_data_sha256)
    fail(plan.smal_data, "changed since the dataset was planned (SHA-256 " + digest +
                             ", planned " + plan.smal_data_sha256 + ")");
  return body::parse_smal_data(bytes, plan.smal_data);
}

// The smal preset's identities: the toys (toys_betas, identities×K') of SMAL's data file when the
// plan names one, else the model's own (the default animal carries them).
RowMatrixXf model_toys(const Plan& plan, const body::Model& model) {
  const std::string source = plan.smal_data.empty() ? model.source() : plan.smal_data;
  const std::optional<body::AnimalIdentities> toys =
      plan.smal_data.empty() ? body::load_animal_identities(model.source())
                             : std::optional(planned_smal_data(plan));
  if (!toys)
    fail(model.source(), "the smal preset's identities are the model's toys (toys_betas, " +
                             std::to_string(plan.identities) +
                             " of them): the default animal has them (`model` default-animal); "
                             "for SMAL's model give its data file (`smal_data`)");
  if (toys->toys_betas.rows() < plan.identities || toys->toys_betas.cols() > model.shape_count())
    fail(join_context(source, "toys_betas"),
         "expected at least " + std::to_string(plan.identities) + " toys of at most " +
             std::to_string(model.shape_count()) + " betas (the shape components of " +
             model.source() + "), got (" + std::to_string(toys->toys_betas.rows()) + "," +
             std::to_string(toys->toys_betas.cols()) + ")");
  return toys->toys_betas.topRows(plan.identities).cast<float>();
}

}  // namespace

SampleMaker::SampleMaker(const Plan& plan, const body::Model& model)
    : state_(std::make_unique<State>(
          State{plan, body::ForwardPass(model), 0, 0, 0, 0, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}})) {
  State& s = *state_;
  s.V = model.vertex_count();
  s.J = model.joint_count();
  SMPLSYNTH_CHECK(!plan.pose_sources.empty());
  // Each table for the model's joints, first: a table for another skeleton is the error to see.
  std::vector<ranges::RangeTable> tables;
  for (const PoseSource& source : plan.pose_sources)
    tables.push_back(
        ranges::resolve_table(source.table, model.arrays().joint_names, model.source()).table);
  const ranges::RangeTable& betas_table = plan.pose_sources.front().table;
  s.K = betas_table.betas.count;
  if (s.K > model.shape_count())
    fail(plan.pose_sources.front().name, "betas: draws " + std::to_string(s.K) +
                                             " components, the model " + model.source() +
                                             " has only " + std::to_string(model.shape_count()));
  s.P = 3 * s.J;

  // 1. Every identity's betas and every pose, once (they are small: identities×K and poses×72).
  if (plan.streams == Streams::kNptReleased) {
    draw_released(model);
    return;
  }
  if (plan.preset == Preset::kSmal) {
    s.betas = model_toys(plan, model);
    s.K = static_cast<int>(s.betas.cols());
  } else {
    const ranges::Sampler betas_sampler(betas_table);
    s.betas.resize(plan.identities, s.K);
    for (std::int64_t i = 0; i < plan.identities; ++i)
      betas_sampler.betas(plan.seed, 0, static_cast<std::uint64_t>(i),
                          std::span<float>(s.betas.row(i).data(), static_cast<std::size_t>(s.K)));
  }
  s.poses.resize(plan.poses, s.P);
  for (std::size_t k = 0; k < plan.pose_sources.size(); ++k) {
    const PoseSource& source = plan.pose_sources[k];
    if (source.motion) {
      s.poses.middleRows(source.first_pose, source.count) = motion_poses(source, model);
      continue;
    }
    const ranges::Sampler sampler(tables[k]);
    for (std::int64_t p = source.first_pose; p < source.first_pose + source.count; ++p)
      sampler.pose(plan.seed, 0, static_cast<std::uint64_t>(p),
                   std::span<float>(s.poses.row(p).data(), static_cast<std::size_t>(s.P)));
  }
  s.redrawn.assign(plan.pose_sources.size(), 0);
  if (plan.reject_intersecting) redraw_intersecting(model, std::move(tables));
}

// Step 2 of the constructor, when the plan asks: the poses whose body intersects itself, again.
void SampleMaker::redraw_intersecting(const body::Model& model,
                                      std::vector<ranges::RangeTable> tables) {
  State& s = *state_;
  const Plan& plan = s.plan;
  const ranges::PartIntersectionTest test(model);
  const Eigen::VectorXf mean_shape = Eigen::VectorXf::Zero(1);
  for (std::size_t k = 0; k < plan.pose_sources.size(); ++k) {
    const PoseSource& source = plan.pose_sources[k];
    if (source.motion) continue;
    const ranges::Sampler sampler(std::move(tables[k]));
    std::int64_t redrawn = 0;
    bool exhausted = false;
#pragma omp parallel for schedule(dynamic) reduction(+ : redrawn) reduction(|| : exhausted)
    for (std::int64_t p = source.first_pose; p < source.first_pose + source.count; ++p) {
      const std::span<float> pose(s.poses.row(p).data(), static_cast<std::size_t>(s.P));
      for (int r = 1;; ++r) {
        const body::Body body = body::forward_body(
            model, mean_shape, Eigen::Map<const Eigen::VectorXf>(pose.data(), s.P));
        if (!test.intersects(body.vertices)) break;
        if (r == kMostDraws) {
          exhausted = true;
          break;
        }
        sampler.pose(plan.seed, static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(p), pose);
        ++redrawn;
      }
    }
    if (exhausted)
      fail(source.name, "some pose intersected itself in all " + std::to_string(kMostDraws) +
                            " draws: the table's poses are not plausible on " + model.source());
    s.redrawn[k] = redrawn;
  }
}

// Step 1 of the constructor with the authors' streams: betas and poses drawn as their generator
// drew them, in double.
void SampleMaker::draw_released(const body::Model& model) {
  State& s = *state_;
  const Plan& plan = s.plan;
  s.reference = reference_model_for(plan, model);
  if (s.J != body::kSmplJointCount)
    fail(model.source(), "the NPT authors' streams pose SMPL's 24 joints; this model has " +
                             std::to_string(s.J));
  const ranges::ReleasedSampler betas_sampler(plan.pose_sources.front().table);
  s.betas64.resize(plan.identities, s.K);
  for (std::int64_t i = 0; i < plan.identities; ++i)
    betas_sampler.betas(static_cast<std::uint64_t>(i),
                        std::span<double>(s.betas64.row(i).data(), static_cast<std::size_t>(s.K)));
  s.poses64.resize(plan.poses, body::kSmplPoseSize);
  for (const PoseSource& source : plan.pose_sources) {
    const ranges::ReleasedSampler sampler(source.table);
    for (std::int64_t p = source.first_pose; p < source.first_pose + source.count; ++p)
      sampler.pose(
          static_cast<std::uint64_t>(p),
          std::span<double, body::kSmplPoseSize>(s.poses64.row(p).data(), body::kSmplPoseSize));
  }
  s.betas = s.betas64.cast<float>();
  s.poses = s.poses64.cast<float>();
}

SampleMaker::~SampleMaker() = default;

body::ReferenceBody SampleMaker::reference_body(std::int64_t identity, std::int64_t pose) const {
  const State& s = *state_;
  SMPLSYNTH_CHECK(s.reference.has_value());
  return body::reference_forward(
      *s.reference, std::span<const double>(s.betas64.row(identity).data(), s.K),
      std::span<const double>(s.poses64.row(pose).data(), body::kSmplPoseSize));
}

// Step 2 of make with the authors' streams: each body through the float64 reference pass.
void SampleMaker::reference_bodies() {
  State& s = *state_;
  const Eigen::Index rows = static_cast<Eigen::Index>(s.body_ids.size());
  s.bodies.vertices.resize(rows, 3 * s.V);
  s.bodies.joints.resize(rows, 3 * s.J);
#pragma omp parallel for schedule(dynamic)
  for (Eigen::Index row = 0; row < rows; ++row) {
    const body::ReferenceBody b = reference_body(s.body_ids[row][0], s.body_ids[row][1]);
    s.bodies.vertices.row(row) =
        Eigen::Map<const Eigen::RowVectorXd>(b.vertices.data(), 3 * s.V).cast<float>();
    s.bodies.joints.row(row) =
        Eigen::Map<const Eigen::RowVectorXd>(b.joints.data(), 3 * s.J).cast<float>();
  }
}

int SampleMaker::vertex_count() const {
  return state_->V;
}
int SampleMaker::joint_count() const {
  return state_->J;
}
int SampleMaker::beta_count() const {
  return state_->K;
}
const std::vector<std::int64_t>& SampleMaker::redrawn() const {
  return state_->redrawn;
}
std::span<const float> SampleMaker::identity_betas(std::int64_t identity) const {
  return {state_->betas.row(identity).data(), static_cast<std::size_t>(state_->K)};
}
std::span<const float> SampleMaker::pose_parameters(std::int64_t pose) const {
  return {state_->poses.row(pose).data(), static_cast<std::size_t>(state_->P)};
}

// Where each mesh's random draws come from, per split (docs/format.md).
struct SampleMaker::MeshStreams {
  std::string permutation[2];  // identity, pose
  std::string noise;           // the pose mesh's vertex noise
  explicit MeshStreams(const std::string& split)
      : permutation{"dataset.permutation.identity." + split, "dataset.permutation.pose." + split},
        noise("dataset.pose-noise." + split) {}
};

namespace {

// Every array of `block` sized for `count` samples: V vertices, J joints, K betas.
void size_block(SampleBlock& block, const Plan& plan, std::int64_t count, std::int64_t V,
                std::int64_t J, std::int64_t K) {
  for (const Role role : kRoles) {
    SampleBlock::Meshes& meshes = block[role];
    meshes.vertices.resize(static_cast<std::size_t>(count * V * 3));
    meshes.joints.resize(static_cast<std::size_t>(count * J * 3));
    meshes.index.resize(static_cast<std::size_t>(count * 2));
    const bool parameters = has_parameters(role);
    meshes.betas.resize(parameters ? static_cast<std::size_t>(count * K) : 0);
    meshes.pose.resize(parameters ? static_cast<std::size_t>(count * 3 * J) : 0);
    meshes.permutation.resize(
        parameters && plan.shuffle_vertices ? static_cast<std::size_t>(count * V) : 0);
  }
}

}  // namespace

// Step 1 of make: the triplets of samples [first, first + count) and their 3·count bodies' betas
// and poses, rows [0,n) identity meshes, [n,2n) pose meshes, [2n,3n) targets.
void SampleMaker::gather_bodies(const SplitPlan& split, std::int64_t first, std::int64_t count) {
  State& s = *state_;
  s.triplets.resize(static_cast<std::size_t>(count));
  s.body_ids.resize(static_cast<std::size_t>(3 * count));
  s.batch_betas.resize(3 * count, s.K);
  s.batch_poses.resize(3 * count, s.P);
  for (std::int64_t n = 0; n < count; ++n) {
    const TripletDraw t = draw_triplet(s.plan, split, first + n);
    s.triplets[static_cast<std::size_t>(n)] = t;
    const std::int64_t identity[3] = {t.identity, t.pose_identity, t.identity};
    const std::int64_t pose[3] = {t.identity_pose, t.pose, t.pose};
    for (int r = 0; r < 3; ++r) {
      s.body_ids[static_cast<std::size_t>(r * count + n)] = {identity[r], pose[r]};
      s.batch_betas.row(r * count + n) = s.betas.row(identity[r]);
      s.batch_poses.row(r * count + n) = s.poses.row(pose[r]);
    }
  }
}

// Step 3 of make, for one mesh: sample first + n's mesh of `role` into row n of block[role]: its
// ids, joints and parameters, then its vertices, noised (the pose mesh) and permuted. `noisy` is
// the caller's scratch.
void SampleMaker::store_mesh(Role role, std::int64_t first, std::int64_t n, std::int64_t count,
                             const MeshStreams& streams, SampleBlock& block,
                             std::vector<float>& noisy) const {
  const State& s = *state_;
  const Plan& plan = s.plan;
  const std::int64_t V = s.V, J = s.J, K = s.K;
  const TripletDraw& t = s.triplets[static_cast<std::size_t>(n)];
  const std::int64_t sample = first + n, row = static_cast<int>(role) * count + n;
  SampleBlock::Meshes& meshes = block[role];
  meshes.index[2 * n] = static_cast<std::int32_t>(role == Role::kPose ? t.pose_identity : t.identity);
  meshes.index[2 * n + 1] =
      static_cast<std::int32_t>(role == Role::kIdentity ? t.identity_pose : t.pose);
  std::copy_n(s.bodies.joints.row(row).data(), J * 3, meshes.joints.data() + n * J * 3);
  if (has_parameters(role)) {
    std::copy_n(s.batch_betas.row(row).data(), K, meshes.betas.data() + n * K);
    std::copy_n(s.batch_poses.row(row).data(), s.P, meshes.pose.data() + n * s.P);
  }
  const float* source = s.bodies.vertices.row(row).data();
  if (role == Role::kPose && plan.pose_noise > 0) {
    RandomStream noise(plan.seed, streams.noise, static_cast<std::uint64_t>(sample));
    noisy.assign(source, source + V * 3);
    for (float& x : noisy)
      x = static_cast<float>(x + plan.pose_noise * noise.normal());
    source = noisy.data();
  }
  float* stored = meshes.vertices.data() + n * V * 3;
  if (!plan.shuffle_vertices) {
    std::copy_n(source, V * 3, stored);
    return;
  }
  // The target reuses the identity's permutation (stored once, with the identity), so the
  // identity's is drawn first (kRoles order).
  const std::int32_t* order = block[Role::kIdentity].permutation.data() + n * V;
  if (role != Role::kTarget) {
    std::int32_t* permutation = meshes.permutation.data() + n * V;
    RandomStream stream(plan.seed, streams.permutation[static_cast<int>(role)],
                        static_cast<std::uint64_t>(sample));
    random_permutation(stream, std::span<std::int32_t>(permutation, static_cast<std::size_t>(V)));
    order = permutation;
  }
  for (std::int64_t k = 0; k < V; ++k)
    std::copy_n(source + 3 * static_cast<std::int64_t>(order[k]), 3, stored + 3 * k);
}

void SampleMaker::make(const SplitPlan& split, std::int64_t first, std::int64_t count,
                       SampleBlock& block) {
  State& s = *state_;
  block.first = first;
  block.count = count;
  // 1. The triplets and the parameters of their bodies.
  gather_bodies(split, first, count);
  // 2. The forward pass of all of them at once (one by one in float64 for the authors' streams).
  if (s.reference)
    reference_bodies();
  else
    s.pass.run(s.batch_betas, s.batch_poses, RowMatrixXf(0, 3), s.bodies);
  // 3. Each mesh stored, samples in parallel.
  size_block(block, s.plan, count, s.V, s.J, s.K);
  const MeshStreams streams(split.name);
#pragma omp parallel for schedule(static)
  for (std::int64_t n = 0; n < count; ++n) {
    std::vector<float> noisy;
    for (const Role role : kRoles) store_mesh(role, first, n, count, streams, block, noisy);
  }
}

}  // namespace smplsynth::dataset

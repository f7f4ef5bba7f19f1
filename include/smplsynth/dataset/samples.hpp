// Making the samples of a plan: the three meshes of each triplet, with the parameters that made
// them, their vertex permutations and the pose mesh's noise.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/body/reference_forward.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/schema.hpp"

namespace smplsynth::dataset {

// Samples [first, first + count) of one split, as they are stored. V vertices, J joints, K betas.
struct SampleBlock {
  struct Meshes {
    std::vector<float> vertices;            // count×V×3, metres; permuted and noisy as planned
    std::vector<float> joints;              // count×J×3, metres; never permuted or noisy
    std::vector<std::int32_t> index;        // count×2: (identity id, pose id) in the plan
    std::vector<float> betas;               // count×K (identity and pose meshes only)
    std::vector<float> pose;                // count×3J, axis-angle radians (identity and pose)
    std::vector<std::int32_t> permutation;  // count×V: stored vertex k is model vertex
                                            // permutation[k] (identity and pose, when shuffling)
  };
  std::int64_t first = 0;
  std::int64_t count = 0;
  std::array<Meshes, 3> meshes;  // by Role
  Meshes& operator[](Role role) { return meshes[static_cast<int>(role)]; }
  const Meshes& operator[](Role role) const { return meshes[static_cast<int>(role)]; }
};

// Makes samples of a plan with one model. Sample n of a split depends only on (plan, model, split,
// n): its triplet (plan.hpp), betas of identity i drawn by ranges::Sampler (stream 0, index i) from
// the first table, pose p drawn from the table that owns p (stream 0, index p) — or, for the
// authors' streams, by ranges::ReleasedSampler and body::reference_forward — ; the vertex
// permutations are Fisher–Yates shuffles from RandomStream(seed, "dataset.permutation.<role>.
// <split>", n) (the target shares the identity's), and the noise is σ·N(0,1) per coordinate of
// each model vertex from RandomStream(seed, "dataset.pose-noise.<split>", n), added before
// permuting. With plan.reject_intersecting, a table pose p whose body at betas 0 intersects itself
// (ranges::PartIntersectionTest, as `ranges validate` counts) is drawn again from stream r, r = 1,
// 2, … (index p), up to kMostDraws draws; the first that does not is kept. Each pose's draws depend
// only on (plan, model, p), so the poses are the same for any threads and pieces, and a pose whose
// first draw passes is the pose made without the option. Not thread-safe; each call is itself
// parallel.
class SampleMaker {
 public:
  SampleMaker(const Plan& plan, const body::Model& model);
  ~SampleMaker();
  SampleMaker(const SampleMaker&) = delete;
  SampleMaker& operator=(const SampleMaker&) = delete;

  void make(const SplitPlan& split, std::int64_t first, std::int64_t count, SampleBlock& block);

  int vertex_count() const;
  int joint_count() const;
  int beta_count() const;
  // betas: K values of identity i; pose: 3J values of pose p (as stored).
  std::span<const float> identity_betas(std::int64_t identity) const;
  std::span<const float> pose_parameters(std::int64_t pose) const;
  // Per pose source (plan order): the draws made again because a body intersected itself (0
  // without plan.reject_intersecting, and for motion sources, whose poses are given).
  const std::vector<std::int64_t>& redrawn() const;
  static constexpr int kMostDraws = 1000;
  // Identity i in pose p through the authors' float64 forward pass, from their float64 draws:
  // plans with Streams::kNptReleased only.
  body::ReferenceBody reference_body(std::int64_t identity, std::int64_t pose) const;

 private:
  struct State;
  struct MeshStreams;
  void gather_bodies(const SplitPlan& split, std::int64_t first, std::int64_t count);
  void draw_released(const body::Model& model);
  void redraw_intersecting(const body::Model& model, std::vector<ranges::RangeTable> tables);
  void reference_bodies();
  void store_mesh(Role role, std::int64_t first, std::int64_t n, std::int64_t count,
                  const MeshStreams& streams, SampleBlock& block, std::vector<float>& noisy) const;
  std::unique_ptr<State> state_;
};

}  // namespace smplsynth::dataset

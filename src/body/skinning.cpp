#include "skinning.hpp"

#include <algorithm>
#include <array>

#include "smplsynth/core/kernel_clones.hpp"
#include "smplsynth/core/simd.hpp"

namespace smplsynth::body::detail {
namespace {

using simd::Floats;
using simd::Ints;
using simd::kLanes;
using simd::load;
using simd::shuffle;
using simd::splat;
using simd::store;
static_assert(SkinningWeights::kBlock == kLanes, "a block of vertices is one vector of each");
constexpr int kEntries = SkinningWeights::kDeltaEntries;

// Shuffle masks that turn 16 interleaved (x,y,z) vertices — three vectors a, b, c — into x, y
// and z vectors and back.
using Mask = std::array<std::int32_t, kLanes>;
struct ShuffleMasks {
  Mask gather_ab[3];  // axis from (a, b): the lanes 3k + axis that lie in a or b
  Mask gather_c[3];   // then from (that, c): keep those lanes, take the rest from c
  Mask pack_xy[3];    // output vector q from (x, y); its z lanes are filled next
  Mask pack_z[3];     // then from (that, z)
};
constexpr ShuffleMasks make_masks() {
  ShuffleMasks m{};
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < kLanes; ++k) {
      const int lane = 3 * k + axis;  // in the 48 lanes of (a, b, c)
      m.gather_ab[axis][k] = lane < 2 * kLanes ? lane : 0;
      m.gather_c[axis][k] = lane < 2 * kLanes ? k : kLanes + lane - 2 * kLanes;
    }
  for (int q = 0; q < 3; ++q)
    for (int k = 0; k < kLanes; ++k) {
      const int lane = q * kLanes + k, vertex = lane / 3, axis = lane % 3;
      m.pack_xy[q][k] = axis == 0 ? vertex : axis == 1 ? kLanes + vertex : 0;
      m.pack_z[q][k] = axis == 2 ? kLanes + vertex : k;
    }
  return m;
}
constexpr ShuffleMasks kMasks = make_masks();

// Blocks [first_block, last_block) of 16 vertices. The delta table has 32·kTables columns (≤ 32
// joints: one table, SMPL; ≤ 64: two, SMPL+H, SMPL-X, SMAL), so a lane's entry D_i(j) is one
// two-source shuffle of the table's row i (vpermt2ps on AVX-512), and with two tables the joint's
// bit 5 picks which (the shuffle reads its index modulo 32).
template <int kTables>
[[gnu::always_inline]] inline void skin_blocks(int first_block, int last_block, int slots,
                                               const std::int32_t* block_joint,
                                               const float* block_weight, const float* delta,
                                               int delta_stride, const float* posed,
                                               const float* transl, float* out) {
  Ints gather_ab[3], gather_c[3], pack_xy[3], pack_z[3];
  for (int axis = 0; axis < 3; ++axis) {
    gather_ab[axis] = load(kMasks.gather_ab[axis].data());
    gather_c[axis] = load(kMasks.gather_c[axis].data());
    pack_xy[axis] = load(kMasks.pack_xy[axis].data());
    pack_z[axis] = load(kMasks.pack_z[axis].data());
  }
  Floats table_low[kTables][kEntries], table_high[kTables][kEntries];
  for (int h = 0; h < kTables; ++h)
    for (int i = 0; i < kEntries; ++i) {
      table_low[h][i] = load(delta + i * delta_stride + 2 * kLanes * h);
      table_high[h][i] = load(delta + i * delta_stride + 2 * kLanes * h + kLanes);
    }
  const Floats tx = splat(transl[0]), ty = splat(transl[1]), tz = splat(transl[2]);
  for (int block = first_block; block < last_block; ++block) {
    // 1. T = Σ_s w_s (A_{j_s} − I), entry by entry, for 16 vertices at once.
    Floats t[kEntries] = {};
    for (int s = 0; s < slots; ++s) {
      const std::size_t at = (static_cast<std::size_t>(block) * slots + s) * kLanes;
      const Ints joint = load(block_joint + at);
      const Floats weight = load(block_weight + at);
      if constexpr (kTables == 1) {
        for (int i = 0; i < kEntries; ++i)
          t[i] += weight * shuffle(table_low[0][i], table_high[0][i], joint);
      } else {
        const Ints in_first = joint < 2 * kLanes;  // all ones where the joint is below 32
        for (int i = 0; i < kEntries; ++i)
          t[i] += weight * (in_first ? shuffle(table_low[0][i], table_high[0][i], joint)
                                     : shuffle(table_low[1][i], table_high[1][i], joint));
      }
    }
    // 2. The block's positions as x, y, z vectors.
    const float* p = posed + static_cast<std::size_t>(block) * 3 * kLanes;
    const Floats a = load(p), b = load(p + kLanes), c = load(p + 2 * kLanes);
    Floats xyz[3];
    for (int axis = 0; axis < 3; ++axis)
      xyz[axis] = shuffle(shuffle(a, b, gather_ab[axis]), c, gather_c[axis]);
    // 3. v = p + T·[p; 1] + transl.
    Floats moved[3];
    const Floats shift[3] = {tx, ty, tz};
    for (int r = 0; r < 3; ++r)
      moved[r] =
          xyz[r] +
          (t[4 * r] * xyz[0] + t[4 * r + 1] * xyz[1] + t[4 * r + 2] * xyz[2] + t[4 * r + 3]) +
          shift[r];
    // 4. Back to interleaved (x,y,z) triples.
    float* o = out + static_cast<std::size_t>(block) * 3 * kLanes;
    for (int q = 0; q < 3; ++q)
      store(o + q * kLanes, shuffle(shuffle(moved[0], moved[1], pack_xy[q]), moved[2], pack_z[q]));
  }
}

// skin_blocks with one table (≤ 32 joints) or two (≤ 64), in the kernels' per-ISA clones.
SMPLSYNTH_KERNEL_CLONES
void skin_blocks_of(int tables, int first_block, int last_block, int slots,
                    const std::int32_t* block_joint, const float* block_weight, const float* delta,
                    int delta_stride, const float* posed, const float* transl, float* out) {
  if (tables == 1)
    skin_blocks<1>(first_block, last_block, slots, block_joint, block_weight, delta, delta_stride,
                   posed, transl, out);
  else
    skin_blocks<2>(first_block, last_block, slots, block_joint, block_weight, delta, delta_stride,
                   posed, transl, out);
}

// One vertex at a time: the tail that does not fill a block, and models with more than 64
// joints. Same formula as skin_blocks.
void skin_vertices(int first, int last, int slots, const std::int32_t* slot_joint,
                   const float* slot_weight, const float* delta, int delta_stride,
                   const float* posed, const float* transl, float* out) {
  for (int v = first; v < last; ++v) {
    float t[kEntries] = {};
    for (int s = 0; s < slots; ++s) {
      const float w = slot_weight[v * slots + s];
      const int j = slot_joint[v * slots + s];
      for (int i = 0; i < kEntries; ++i)
        t[i] += w * delta[i * delta_stride + j];
    }
    const float* p = posed + 3 * v;
    for (int r = 0; r < 3; ++r)
      out[3 * v + r] =
          p[r] + (t[4 * r] * p[0] + t[4 * r + 1] * p[1] + t[4 * r + 2] * p[2] + t[4 * r + 3]) +
          transl[r];
  }
}

}  // namespace

SkinningWeights::SkinningWeights(const SparseRowMatrixXf& weights)
    : vertices_(static_cast<int>(weights.rows())) {
  const int J = static_cast<int>(weights.cols());
  // One or two tables of 32 columns for the vector blocks; beyond 64 joints, whole vectors.
  tables_ = J <= 2 * kLanes ? 1 : J <= 4 * kLanes ? 2 : 0;
  delta_stride_ = tables_ > 0 ? 2 * kLanes * tables_ : simd::padded(J);
  slots_ = 1;
  for (int v = 0; v < vertices_; ++v)
    slots_ = std::max(
        slots_, static_cast<int>(weights.outerIndexPtr()[v + 1] - weights.outerIndexPtr()[v]));
  // Unused slots: weight 0 on joint 0, which adds exactly nothing.
  slot_joint_.assign(static_cast<std::size_t>(vertices_) * slots_, 0);
  slot_weight_.assign(static_cast<std::size_t>(vertices_) * slots_, 0.0f);
  const int blocks = vertices_ / kLanes;
  block_joint_.assign(static_cast<std::size_t>(blocks) * slots_ * kLanes, 0);
  block_weight_.assign(block_joint_.size(), 0.0f);
  for (int v = 0; v < vertices_; ++v) {
    int s = 0;
    for (SparseRowMatrixXf::InnerIterator it(weights, v); it; ++it, ++s) {
      slot_joint_[v * slots_ + s] = static_cast<std::int32_t>(it.col());
      slot_weight_[v * slots_ + s] = it.value();
      if (v / kLanes < blocks) {
        const std::size_t at =
            (static_cast<std::size_t>(v / kLanes) * slots_ + s) * kLanes + v % kLanes;
        block_joint_[at] = static_cast<std::int32_t>(it.col());
        block_weight_[at] = it.value();
      }
    }
  }
}

void SkinningWeights::skin(int first, int last, const float* delta, const float* posed,
                           const float* transl, float* out) const {
  int v = first;
  if (tables_ > 0) {
    const int last_block = last / kLanes;
    if (first / kLanes < last_block) {
      skin_blocks_of(tables_, first / kLanes, last_block, slots_, block_joint_.data(),
                     block_weight_.data(), delta, delta_stride_, posed, transl, out);
      v = last_block * kLanes;
    }
  }
  skin_vertices(v, last, slots_, slot_joint_.data(), slot_weight_.data(), delta, delta_stride_,
                posed, transl, out);
}

}  // namespace smplsynth::body::detail

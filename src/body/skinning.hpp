// Linear blend skinning: v = p + Σ_s w_s (A_{j_s} − I)·[p; 1] + transl, over a model's sparse
// weights. This is docs/design.md §4's T·[p;1] with T = Σ w A, rewritten as I + Σ w (A − I) using
// Σ w = 1 (checked at load): the rest pose then gives p back exactly, and summing small deltas
// loses less precision than summing near-identity matrices.
#pragma once

#include <cstdint>
#include <vector>

#include "smplsynth/body/model.hpp"
#include "smplsynth/core/aligned_buffer.hpp"

namespace smplsynth::body::detail {

class SkinningWeights {
 public:
  static constexpr int kBlock = 16;         // vertices per vector block
  static constexpr int kDeltaEntries = 12;  // (A_j − I) as a row-major 3×4

  SkinningWeights() = default;
  // weights: V×J, rows summing to 1.
  explicit SkinningWeights(const SparseRowMatrixXf& weights);

  // Floats per row of the delta table (≥ J: 32 up to 32 joints, 64 up to 64, else a multiple
  // of 16).
  int delta_stride() const { return delta_stride_; }
  int slots() const { return slots_; }  // the most nonzero weights of any vertex

  // Skins vertices [first, last); first must be a multiple of kBlock.
  //   delta:  kDeltaEntries rows × delta_stride(): row i, column j = entry i of A_j − I
  //   posed:  3V floats, metres (v_posed);  transl: 3 floats;  out: 3V floats, metres
  void skin(int first, int last, const float* delta, const float* posed, const float* transl,
            float* out) const;

 private:
  int vertices_ = 0;
  int slots_ = 0;
  int delta_stride_ = 32;
  int tables_ = 0;  // 1 (J ≤ 32) or 2 (J ≤ 64): a block's joints index tables of two registers
  // Per vertex (the tail that does not fill a block, and models with J > 64): V×slots.
  std::vector<std::int32_t> slot_joint_;
  std::vector<float> slot_weight_;
  // Per block of kBlock vertices, slot-major: [block][slot][kBlock].
  std::vector<std::int32_t> block_joint_;
  std::vector<float> block_weight_;
};

}  // namespace smplsynth::body::detail

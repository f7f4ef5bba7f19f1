// A linear basis packed for batched blending: out_b = base_b + Σ_p coef_b,p · dirs_p.
// Serves both SMPL blend steps: shape (dirs = shapedirs, coef = betas) and pose (dirs = posedirs,
// coef = the pose feature). One cache-friendly kernel instead of a general GEMM because it fixes
// the order of every sum: each output element is base + c₀d₀ + c₁d₁ + … in order p = 0, 1, …,
// whatever the batch size, the thread count or a body's place in the batch (docs/design.md §3).
#pragma once

#include <cstddef>

#include "smplsynth/body/model.hpp"
#include "smplsynth/core/aligned_buffer.hpp"

namespace smplsynth::body::detail {

class BlendBasis {
 public:
  // Floats per tile: the kernel keeps 4 bodies × kTile accumulators in vector registers.
  static constexpr int kTile = 64;

  BlendBasis() = default;
  // dirs: 3V×D row-major, SMPL's (V,3,D) layout: D = K for shapedirs, P for posedirs.
  explicit BlendBasis(const RowMatrixXf& dirs);

  int count() const { return count_; }                       // D
  int length() const { return length_; }                     // 3V
  int padded_length() const { return tile_count_ * kTile; }  // 3V rounded up to a whole tile

  // For b < batch: out[b·out_stride + n] = base[b·base_stride + n] + Σ_p coef[b·coef_stride + p]
  // · dirs[n][p], for n < padded_length() (padding lanes get base's padding: keep it zero).
  // base_stride 0 shares one base row across the batch. base and out rows must be 64-byte
  // aligned and padded_length() long. Parallel over tiles (OpenMP).
  void apply(int batch, const float* coef, std::ptrdiff_t coef_stride, const float* base,
             std::ptrdiff_t base_stride, float* out, std::ptrdiff_t out_stride) const;

 private:
  int count_ = 0;
  int length_ = 0;
  int tile_count_ = 0;
  AlignedFloats packed_;  // [tile][p][kTile]: one tile's D rows are contiguous
};

}  // namespace smplsynth::body::detail

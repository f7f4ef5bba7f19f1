#include "blend_basis.hpp"

#include "smplsynth/core/kernel_clones.hpp"
#include "smplsynth/core/simd.hpp"

namespace smplsynth::body::detail {
namespace {

using simd::kLanes;
constexpr int kVectors = BlendBasis::kTile / kLanes;
// The tiles are 64-byte aligned (BlendBasis), so the kernels read them as aligned vectors.
using Vec = simd::Floats;

// Four bodies × one tile. dirs: D×kTile (this tile), coef rows at coef_stride.
SMPLSYNTH_KERNEL_CLONES
void blend_tile_4(const float* dirs, int count, const float* coef, std::ptrdiff_t coef_stride,
                  const float* const* base, float* const* out) {
  Vec acc[4][kVectors];
  for (int r = 0; r < 4; ++r)
    for (int q = 0; q < kVectors; ++q)
      acc[r][q] = *reinterpret_cast<const Vec*>(base[r] + q * kLanes);
  for (int p = 0; p < count; ++p) {
    const Vec* d = reinterpret_cast<const Vec*>(dirs + p * BlendBasis::kTile);
    for (int r = 0; r < 4; ++r) {
      const float c = coef[r * coef_stride + p];
      for (int q = 0; q < kVectors; ++q)
        acc[r][q] += c * d[q];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int q = 0; q < kVectors; ++q)
      *reinterpret_cast<Vec*>(out[r] + q * kLanes) = acc[r][q];
}

// One body × one tile, the same sum in the same order as blend_tile_4.
SMPLSYNTH_KERNEL_CLONES
void blend_tile_1(const float* dirs, int count, const float* coef, const float* base, float* out) {
  Vec acc[kVectors];
  for (int q = 0; q < kVectors; ++q)
    acc[q] = *reinterpret_cast<const Vec*>(base + q * kLanes);
  for (int p = 0; p < count; ++p) {
    const Vec* d = reinterpret_cast<const Vec*>(dirs + p * BlendBasis::kTile);
    const float c = coef[p];
    for (int q = 0; q < kVectors; ++q)
      acc[q] += c * d[q];
  }
  for (int q = 0; q < kVectors; ++q)
    *reinterpret_cast<Vec*>(out + q * kLanes) = acc[q];
}

}  // namespace

BlendBasis::BlendBasis(const RowMatrixXf& dirs)
    : count_(static_cast<int>(dirs.cols())),
      length_(static_cast<int>(dirs.rows())),
      tile_count_((length_ + kTile - 1) / kTile),
      packed_(static_cast<std::size_t>(tile_count_) * count_ * kTile) {
  for (int n = 0; n < length_; ++n) {
    float* tile = packed_.data() + static_cast<std::size_t>(n / kTile) * count_ * kTile;
    for (int p = 0; p < count_; ++p)
      tile[p * kTile + n % kTile] = dirs(n, p);
  }
}

void BlendBasis::apply(int batch, const float* coef, std::ptrdiff_t coef_stride, const float* base,
                       std::ptrdiff_t base_stride, float* out, std::ptrdiff_t out_stride) const {
#pragma omp parallel for schedule(static)
  for (int t = 0; t < tile_count_; ++t) {
    const float* dirs = packed_.data() + static_cast<std::size_t>(t) * count_ * kTile;
    const std::ptrdiff_t offset = static_cast<std::ptrdiff_t>(t) * kTile;
    int b = 0;
    for (; b + 4 <= batch; b += 4) {
      const float* bases[4];
      float* outs[4];
      for (int r = 0; r < 4; ++r) {
        bases[r] = base + (b + r) * base_stride + offset;
        outs[r] = out + (b + r) * out_stride + offset;
      }
      blend_tile_4(dirs, count_, coef + b * coef_stride, coef_stride, bases, outs);
    }
    for (; b < batch; ++b)
      blend_tile_1(dirs, count_, coef + b * coef_stride, base + b * base_stride + offset,
                   out + b * out_stride + offset);
  }
}

}  // namespace smplsynth::body::detail

#include "packed_gemm.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/kernel_clones.hpp"
#include "smplsynth/core/simd.hpp"

namespace smplsynth::transfer::detail {
namespace {

using simd::Floats;
using simd::kLanes;
using simd::load;
using simd::store;
constexpr int kVectors = kColumns / kLanes;

// One kRows × kColumns tile of Y over `depth` input channels:
//   w: depth × kRows (packed panel), x: depth × kColumns (packed panel, 64-byte aligned),
//   y: kRows rows at stride ldy. first: start from the bias, else add to what y holds.
SMPLSYNTH_KERNEL_CLONES
void tile_kernel(int depth, const float* __restrict w, const float* __restrict x,
                 float* __restrict y, std::ptrdiff_t ldy, const float* __restrict bias,
                 bool first) {
  // The bias in every lane, exactly (a −0 stays −0, where simd::splat would make it +0).
  Floats acc[kRows][kVectors];
  for (int i = 0; i < kRows; ++i)
    for (int q = 0; q < kVectors; ++q)
      acc[i][q] = first ? bias[i] - Floats{} : load(y + i * ldy + q * kLanes);
  for (int k = 0; k < depth; ++k) {
    const float* row = x + k * kColumns;
    Floats xs[kVectors];
    for (int q = 0; q < kVectors; ++q)
      xs[q] = load(row + q * kLanes);
    for (int i = 0; i < kRows; ++i) {
      const float weight = w[k * kRows + i];
      for (int q = 0; q < kVectors; ++q)
        acc[i][q] += weight * xs[q];
    }
  }
  for (int i = 0; i < kRows; ++i)
    for (int q = 0; q < kVectors; ++q)
      store(y + i * ldy + q * kLanes, acc[i][q]);
}

// Copies X[k0 : k0+depth, j0 : j0+width] into kColumns-wide panels, zero-padding the last.
void pack_columns(const float* x, std::ptrdiff_t ldx, int k0, int depth, int j0, int width,
                  float* panels) {
  for (int p = 0; p * kColumns < width; ++p) {
    const int begin = j0 + p * kColumns;
    const int count = std::min(kColumns, j0 + width - begin);
    float* panel = panels + static_cast<std::ptrdiff_t>(p) * depth * kColumns;
    for (int k = 0; k < depth; ++k) {
      std::memcpy(panel + k * kColumns, x + (k0 + k) * ldx + begin, count * sizeof(float));
      if (count < kColumns)
        std::memset(panel + k * kColumns + count, 0, (kColumns - count) * sizeof(float));
    }
  }
}

}  // namespace

PackedMatrix::PackedMatrix(const Eigen::Ref<const RowMatrixXf>& weights,
                           const Eigen::Ref<const Eigen::VectorXf>& bias)
    : rows_(static_cast<int>(weights.rows())),
      cols_(static_cast<int>(weights.cols())),
      panel_count_((rows_ + kRows - 1) / kRows),
      packed_(static_cast<std::size_t>(panel_count_) * kRows * cols_, 0.0f),
      bias_(static_cast<std::size_t>(panel_count_) * kRows, 0.0f) {
  SMPLSYNTH_CHECK(bias.size() == 0 || bias.size() == rows_);
  for (int i = 0; i < static_cast<int>(bias.size()); ++i)
    bias_[i] = bias[i];
  std::size_t offset = 0;
  for (int k0 = 0; k0 < cols_; k0 += kDepth) {
    const int depth = std::min(kDepth, cols_ - k0);
    for (int p = 0; p < panel_count_; ++p, offset += static_cast<std::size_t>(depth) * kRows)
      for (int k = 0; k < depth; ++k)
        for (int i = 0; i < kRows; ++i)
          if (const int row = p * kRows + i; row < rows_)
            packed_[offset + k * kRows + i] = weights(row, k0 + k);
  }
}

void PackedMatrix::multiply(const float* x, std::ptrdiff_t ldx, int n, float* y, std::ptrdiff_t ldy,
                            GemmScratch& scratch) const {
  const int blocks = (n + kBlockColumns - 1) / kBlockColumns;
  const int threads = std::max(1, std::min(omp_get_max_threads(), blocks));
  if (static_cast<int>(scratch.panels.size()) < threads) scratch.panels.resize(threads);
  for (int t = 0; t < threads; ++t)
    scratch.panels[t].resize(static_cast<std::size_t>(kDepth) * kBlockColumns);

#pragma omp parallel for schedule(static) num_threads(threads)
  for (int b = 0; b < blocks; ++b) {
    float* panels = scratch.panels[omp_get_thread_num()].data();
    const int j0 = b * kBlockColumns;
    const int width = std::min(kBlockColumns, n - j0);
    alignas(64) float edge[kRows * kColumns];  // for tiles that overhang C_out or n
    std::size_t offset = 0;
    for (int k0 = 0; k0 < cols_; k0 += kDepth) {
      const int depth = std::min(kDepth, cols_ - k0);
      const bool first = k0 == 0;
      pack_columns(x, ldx, k0, depth, j0, width, panels);
      for (int p = 0; p < panel_count_; ++p) {
        const float* w = packed_.data() + offset + static_cast<std::size_t>(p) * depth * kRows;
        const float* bias = bias_.data() + p * kRows;
        const int row0 = p * kRows;
        const int rows = std::min(kRows, rows_ - row0);
        for (int c = 0; c * kColumns < width; ++c) {
          const float* panel = panels + static_cast<std::ptrdiff_t>(c) * depth * kColumns;
          const int col0 = j0 + c * kColumns;
          const int cols = std::min(kColumns, j0 + width - col0);
          float* tile = y + row0 * ldy + col0;
          if (rows == kRows && cols == kColumns) {
            tile_kernel(depth, w, panel, tile, ldy, bias, first);
            continue;
          }
          if (!first)
            for (int i = 0; i < rows; ++i)
              std::memcpy(edge + i * kColumns, tile + i * ldy, cols * sizeof(float));
          tile_kernel(depth, w, panel, edge, kColumns, bias, first);
          for (int i = 0; i < rows; ++i)
            std::memcpy(tile + i * ldy, edge + i * kColumns, cols * sizeof(float));
        }
      }
      offset += static_cast<std::size_t>(depth) * kRows * panel_count_;
    }
  }
}

}  // namespace smplsynth::transfer::detail

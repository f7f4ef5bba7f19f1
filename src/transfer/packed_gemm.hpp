// Y = W·X + b, the product behind every 1×1 convolution of the transfer network.
//
// W (C_out×C_in) is constant, so it is packed once, at load time, into panels of kRows rows;
// X (C_in×V) and Y (C_out×V) are row-major (one row per channel, PyTorch's (C, V) layout). The
// product runs in blocks of kDepth input channels × kBlockColumns vertices: each block of X is
// copied into panels of kColumns vertices (L2-resident), and a register-blocked kernel computes a
// kRows × kColumns tile of Y per call (24 AVX-512 accumulators), compiled per ISA level
// (kernel_clones.hpp), so the portable build runs AVX-512 code where the CPU has it. Threads
// (OpenMP) take whole blocks of vertices, so no two write the same output.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "smplsynth/core/aligned_buffer.hpp"
#include "smplsynth/core/matrix.hpp"

namespace smplsynth::transfer::detail {

inline constexpr int kRows = 8;            // output channels per kernel tile
inline constexpr int kColumns = 48;        // vertices per kernel tile (3 × 16 lanes)
inline constexpr int kDepth = 256;         // input channels per block
inline constexpr int kBlockColumns = 192;  // vertices per block (4 tiles)

// Per-thread panels of X, reused between products (they only grow).
struct GemmScratch {
  std::vector<AlignedFloats> panels;
};

class PackedMatrix {
 public:
  PackedMatrix() = default;
  // weights: C_out×C_in row-major, bias: C_out (or empty for zero). Packed in float.
  PackedMatrix(const Eigen::Ref<const RowMatrixXf>& weights,
               const Eigen::Ref<const Eigen::VectorXf>& bias);

  int rows() const { return rows_; }  // C_out
  int cols() const { return cols_; }  // C_in

  // y[i·ldy + v] = Σ_k W[i,k]·x[k·ldx + v] + b[i] for i < C_out, v < n. x: C_in rows of at
  // least n floats, y: C_out rows; ldx, ldy in floats. Parallel over vertex blocks.
  void multiply(const float* x, std::ptrdiff_t ldx, int n, float* y, std::ptrdiff_t ldy,
                GemmScratch& scratch) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  int panel_count_ = 0;        // ⌈C_out / kRows⌉
  std::vector<float> packed_;  // for each depth block, for each panel: depth × kRows (k-major)
  std::vector<float> bias_;    // panel_count_ × kRows, zero-padded
};

}  // namespace smplsynth::transfer::detail

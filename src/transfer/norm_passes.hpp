// Instance norm, SPAdaIN and ReLU fused into single passes over a layer's activations.
//
// A layer's activations are C rows of V floats (one row per channel) at a stride `ld` that is a
// multiple of 16 floats; writes may touch the padding between n and ld. Every pass works one
// channel at a time, so the row (V floats, ~27 KB for SMPL) stays in cache between computing its
// statistics and normalising it; channels are spread over threads (OpenMP).
//
// Instance norm (PyTorch InstanceNorm1d, affine off, eps 1e-5): IN(x) = (x − mean)/√(var + eps),
// mean and biased variance over the V values of the channel, accumulated in double.
// SPAdaIN (seed Table 2): SPAdaIN(x, id) = γ(id) ⊙ IN(x) + β(id), with γ, β 1×1 convolutions of
// the identity's centred coordinates (3 → C). The max-pool variant's first block skips the IN.
#pragma once

#include <cstddef>

namespace smplsynth::transfer::detail {

// The identity mesh's centred coordinates as three rows (x, y, z) of n floats, padded to ld.
struct IdentityRows {
  const float* x;
  const float* y;
  const float* z;
  int n;
};

// One channel's γ and β: γ_v = gamma[0]·x_v + gamma[1]·y_v + gamma[2]·z_v + gamma[3], same for β.
struct Modulation {
  float gamma[4];
  float beta[4];
};

// The mean and 1/√(var + 1e-5) of n values.
struct NormCoefficients {
  float mean;
  float scale;
};
NormCoefficients instance_norm_coefficients(const float* row, int n);

// x ← relu(IN(x)), in place: the encoder's layers.
void instance_norm_relu(float* x, std::ptrdiff_t ld, int channels, int n);

// out[c] = max over the n vertices of relu(IN(x))[c]: the max-pool variant's pose feature.
void instance_norm_relu_max(const float* x, std::ptrdiff_t ld, int channels, int n, float* out);

// The start of a SPAdaIN block, reading x once for both of its branches:
//   first[c] = relu(SPAdaIN₁(x)[c]), residual[c] = relu(SPAdaIN_res(x)[c]).
// modulation_first / modulation_residual: C entries. normalize = false skips the IN.
void spadain_relu_pair(const float* x, std::ptrdiff_t ld, int channels, const IdentityRows& id,
                       const Modulation* modulation_first, const Modulation* modulation_residual,
                       bool normalize, float* first, float* residual);

// x ← relu(SPAdaIN(x)), in place: the middle of a SPAdaIN block.
void spadain_relu(float* x, std::ptrdiff_t ld, int channels, const IdentityRows& id,
                  const Modulation* modulation, bool normalize);

// x[c][v] = base[c] + w[3c]·id.x_v + w[3c+1]·id.y_v + w[3c+2]·id.z_v: the max-pool variant's
// first decoder convolution, whose pose input is the same for every vertex.
void affine_in_identity(const float* base, const float* w, const IdentityRows& id, int channels,
                        float* x, std::ptrdiff_t ld);

}  // namespace smplsynth::transfer::detail

#include "norm_passes.hpp"

#include <algorithm>
#include <cmath>

#include "smplsynth/core/kernel_clones.hpp"
#include "smplsynth/core/simd.hpp"

namespace smplsynth::transfer::detail {
namespace {

using simd::Floats;
using simd::kLanes;
using simd::load;
using simd::padded;
using simd::splat;
using simd::store;
constexpr double kEps = 1e-5;  // PyTorch's InstanceNorm1d default
typedef float HalfVec __attribute__((vector_size(8 * sizeof(float))));
typedef double DoubleVec __attribute__((vector_size(8 * sizeof(double))));

// The helpers below are always inlined, as simd.hpp's are: no 64-byte vector crosses a call.

// γ or β of 16 vertices: c[0]·x + c[1]·y + c[2]·z + c[3].
[[gnu::always_inline]] inline Floats modulation(const float c[4], const IdentityRows& id, int v) {
  return c[0] * load(id.x + v) + c[1] * load(id.y + v) + c[2] * load(id.z + v) + c[3];
}
[[gnu::always_inline]] inline Floats relu(Floats a) {
  return a > 0 ? a : Floats{};
}

// out = relu(γ ⊙ (x − mean)·scale + β) over the padded row.
SMPLSYNTH_KERNEL_CLONES
void modulate_row(const float* x, NormCoefficients norm, const IdentityRows& id,
                  const Modulation& m, float* out) {
  for (int v = 0; v < padded(id.n); v += kLanes) {
    const Floats normalized = (load(x + v) - norm.mean) * norm.scale;
    store(out + v, relu(modulation(m.gamma, id, v) * normalized + modulation(m.beta, id, v)));
  }
}

// Both branches of a block's start from one read of x.
SMPLSYNTH_KERNEL_CLONES
void modulate_row_pair(const float* x, NormCoefficients norm, const IdentityRows& id,
                       const Modulation& m1, const Modulation& m2, float* out1, float* out2) {
  for (int v = 0; v < padded(id.n); v += kLanes) {
    const Floats normalized = (load(x + v) - norm.mean) * norm.scale;
    store(out1 + v, relu(modulation(m1.gamma, id, v) * normalized + modulation(m1.beta, id, v)));
    store(out2 + v, relu(modulation(m2.gamma, id, v) * normalized + modulation(m2.beta, id, v)));
  }
}

SMPLSYNTH_KERNEL_CLONES
void normalize_relu_row(float* x, int n, NormCoefficients norm) {
  for (int v = 0; v < padded(n); v += kLanes)
    store(x + v, relu((load(x + v) - norm.mean) * norm.scale));
}

SMPLSYNTH_KERNEL_CLONES
float row_max(const float* x, int n) {
  const int whole = n / kLanes * kLanes;
  Floats lanes = splat(x[0]);
  for (int v = 0; v < whole; v += kLanes)
    lanes = load(x + v) > lanes ? load(x + v) : lanes;
  float best = x[0];
  for (int lane = 0; lane < kLanes; ++lane)
    best = std::max(best, lanes[lane]);
  for (int v = whole; v < n; ++v)
    best = std::max(best, x[v]);
  return best;
}

SMPLSYNTH_KERNEL_CLONES
void affine_row(const float coefficients[4], const IdentityRows& id, float* out) {
  for (int v = 0; v < padded(id.n); v += kLanes)
    store(out + v, modulation(coefficients, id, v));
}

}  // namespace

// Two passes over the row (it is in cache for the second): the mean, then the mean squared
// deviation, both summed in double lanes, 16 values at a time.
SMPLSYNTH_KERNEL_CLONES
NormCoefficients instance_norm_coefficients(const float* row, int n) {
  const int whole = n / kLanes * kLanes;
  DoubleVec low{}, high{};
  for (int v = 0; v < whole; v += kLanes) {
    low += __builtin_convertvector(*reinterpret_cast<const HalfVec*>(row + v), DoubleVec);
    high += __builtin_convertvector(*reinterpret_cast<const HalfVec*>(row + v + 8), DoubleVec);
  }
  double sum = 0.0;
  for (int lane = 0; lane < 8; ++lane)
    sum += low[lane] + high[lane];
  for (int v = whole; v < n; ++v)
    sum += row[v];
  const double mean = sum / n;

  low = DoubleVec{};
  high = DoubleVec{};
  for (int v = 0; v < whole; v += kLanes) {
    const DoubleVec a =
        __builtin_convertvector(*reinterpret_cast<const HalfVec*>(row + v), DoubleVec) - mean;
    const DoubleVec b =
        __builtin_convertvector(*reinterpret_cast<const HalfVec*>(row + v + 8), DoubleVec) - mean;
    low += a * a;
    high += b * b;
  }
  double squares = 0.0;
  for (int lane = 0; lane < 8; ++lane)
    squares += low[lane] + high[lane];
  for (int v = whole; v < n; ++v)
    squares += (row[v] - mean) * (row[v] - mean);
  return {static_cast<float>(mean), static_cast<float>(1.0 / std::sqrt(squares / n + kEps))};
}

void instance_norm_relu(float* x, std::ptrdiff_t ld, int channels, int n) {
#pragma omp parallel for schedule(static)
  for (int c = 0; c < channels; ++c)
    normalize_relu_row(x + c * ld, n, instance_norm_coefficients(x + c * ld, n));
}

void instance_norm_relu_max(const float* x, std::ptrdiff_t ld, int channels, int n, float* out) {
  // (x − mean)·scale with scale > 0, and relu, never reorder values (also in floating point), so
  // the max of the normalised row is the normalised max.
#pragma omp parallel for schedule(static)
  for (int c = 0; c < channels; ++c) {
    const NormCoefficients norm = instance_norm_coefficients(x + c * ld, n);
    out[c] = std::max((row_max(x + c * ld, n) - norm.mean) * norm.scale, 0.0f);
  }
}

void spadain_relu_pair(const float* x, std::ptrdiff_t ld, int channels, const IdentityRows& id,
                       const Modulation* modulation_first, const Modulation* modulation_residual,
                       bool normalize, float* first, float* residual) {
#pragma omp parallel for schedule(static)
  for (int c = 0; c < channels; ++c) {
    const float* row = x + c * ld;
    const NormCoefficients norm =
        normalize ? instance_norm_coefficients(row, id.n) : NormCoefficients{0.0f, 1.0f};
    modulate_row_pair(row, norm, id, modulation_first[c], modulation_residual[c], first + c * ld,
                      residual + c * ld);
  }
}

void spadain_relu(float* x, std::ptrdiff_t ld, int channels, const IdentityRows& id,
                  const Modulation* modulation, bool normalize) {
#pragma omp parallel for schedule(static)
  for (int c = 0; c < channels; ++c) {
    float* row = x + c * ld;
    const NormCoefficients norm =
        normalize ? instance_norm_coefficients(row, id.n) : NormCoefficients{0.0f, 1.0f};
    modulate_row(row, norm, id, modulation[c], row);
  }
}

void affine_in_identity(const float* base, const float* w, const IdentityRows& id, int channels,
                        float* x, std::ptrdiff_t ld) {
#pragma omp parallel for schedule(static)
  for (int c = 0; c < channels; ++c) {
    const float coefficients[4] = {w[3 * c], w[3 * c + 1], w[3 * c + 2], base[c]};
    affine_row(coefficients, id, x + c * ld);
  }
}

}  // namespace smplsynth::transfer::detail

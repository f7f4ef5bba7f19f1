// The 16-lane vectors of the hot kernels (skinning, the transfer network's norm passes and
// packed GEMM), in GCC's vector extension: one AVX-512 register, two AVX2 or four SSE ones, so
// the kernels' per-ISA clones (kernel_clones.hpp) each compile the same source to their widest
// registers. The helpers are always inlined into those clones: a 64-byte vector never crosses a
// call, whose ABI would differ between the clones (a file that includes this one needs GCC's
// -Wno-psabi, set in CMakeLists.txt, to silence the note that says so).
#pragma once

#include <cstdint>

namespace smplsynth::simd {

inline constexpr int kLanes = 16;
typedef float Floats __attribute__((vector_size(kLanes * sizeof(float))));
typedef std::int32_t Ints __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

// Lanes from and to memory of any alignment. Typed accesses, not std::memcpy (which may write
// anything): GCC lets a vector of floats alias only floats, so a store here cannot change the
// pointers and counts a kernel's loop reads, and they stay in registers.
typedef float UnalignedFloats
    __attribute__((vector_size(kLanes * sizeof(float)), aligned(alignof(float))));
typedef std::int32_t UnalignedInts
    __attribute__((vector_size(kLanes * sizeof(std::int32_t)), aligned(alignof(std::int32_t))));
[[gnu::always_inline]] inline Floats load(const float* p) {
  return *reinterpret_cast<const UnalignedFloats*>(p);
}
[[gnu::always_inline]] inline Ints load(const std::int32_t* p) {
  return *reinterpret_cast<const UnalignedInts*>(p);
}
[[gnu::always_inline]] inline void store(float* p, Floats v) {
  *reinterpret_cast<UnalignedFloats*>(p) = v;
}

// Every lane x, but +0 for a −0. Written 0 + x: x − 0 would keep a −0, but GCC folds it to a bare
// broadcast, which in a helper it then builds lane by lane in some clones (skin_blocks' did).
[[gnu::always_inline]] inline Floats splat(float x) {
  return Floats{} + x;
}

// Lane k of the result is lane mask[k] of the 32 lanes (low, high): vpermt2ps on AVX-512.
[[gnu::always_inline]] inline Floats shuffle(Floats low, Floats high, Ints mask) {
#if defined(__clang__)
  Floats out;  // clang has no variable two-source shuffle builtin
  for (int k = 0; k < kLanes; ++k)
    out[k] = mask[k] < kLanes ? low[mask[k]] : high[mask[k] - kLanes];
  return out;
#else
  return __builtin_shuffle(low, high, mask);
#endif
}

// `n` rounded up to whole vectors: the padded length of a row the kernels run over in vectors.
constexpr int padded(int n) {
  return (n + kLanes - 1) / kLanes * kLanes;
}

}  // namespace smplsynth::simd

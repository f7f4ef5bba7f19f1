// Hot kernels are compiled once per x86-64 ISA level and picked at load time (GCC target_clones),
// so one portable binary runs AVX-512 code where it can without -march=native.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SMPLSYNTH_NO_CLONES)
#define SMPLSYNTH_KERNEL_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SMPLSYNTH_KERNEL_CLONES
#endif

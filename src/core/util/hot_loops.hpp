// Marks the few hottest loops of the library (the Allan sums): compiled twice,
// for AVX2 and for the baseline ISA, and picked at load time (GCC/Clang
// target_clones, an ifunc). Their reductions are vectorised by OpenMP simd
// pragmas (-fopenmp-simd: no OpenMP runtime) rather than -ffast-math, so the
// rest of the code keeps strict IEEE semantics. Off under Address- and
// ThreadSanitizer: ifunc resolvers run before the sanitizer runtime is up.
#pragma once

#if defined(__x86_64__) && defined(__ELF__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define GYRF_HOT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GYRF_HOT_CLONES
#endif

#pragma once

/// Marks a function whose loops are written for the compiler to vectorise (data in columns,
/// no branches): it is compiled for x86-64-v4 (AVX-512), x86-64-v3 (AVX2, FMA) and the
/// baseline, and the best one for the machine is chosen when the program starts. Only bounds
/// and filters run in such loops; an exact answer never depends on which copy ran.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define PILESAFE_VECTORISED __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PILESAFE_VECTORISED
#endif

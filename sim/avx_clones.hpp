#pragma once
// JAMFLOW_AVX_CLONE: an AVX clone of a loop beside the baseline x86-64 one, chosen at run time
// (gnu::target_clones), where the build enables it (sim/CMakeLists.txt, x86-64). "avx" adds no
// FMA, so both clones do the same IEEE operations: the same bits on every machine. What it buys
// is 4-wide vectors in the kick and drift, and SSE4.1's roundsd for the list scan's floors.
#ifdef JAMFLOW_AVX_CLONES
#define JAMFLOW_AVX_CLONE [[gnu::target_clones("avx", "default")]]
#else
#define JAMFLOW_AVX_CLONE
#endif

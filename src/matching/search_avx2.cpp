// The searches compiled for AVX2: CMake builds this file alone with -mavx2 (no FMA, so every distance rounds as
// in the baseline copy) where the compiler has it, and defines ROBICP_KDTREE_AVX2 (see kdtree.cpp's kernels()).
#if defined(ROBICP_KDTREE_AVX2)
#if !defined(__AVX2__)
#error "search_avx2.cpp must be compiled with -mavx2"
#endif
#define ROBICP_ISA avx2
#include "search_kernels.hpp"
#endif

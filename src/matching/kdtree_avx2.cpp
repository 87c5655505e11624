// The kd-tree's packet search compiled for AVX2: CMake builds this file alone with -mavx2 (no FMA, so every
// distance rounds as in the baseline copy), and KdTree calls it only on a CPU that has AVX2.
#if defined(ROBICP_KDTREE_AVX2)
#if !defined(__AVX2__)
#error "kdtree_avx2.cpp must be compiled with -mavx2"
#endif
#define ROBICP_ISA avx2
#include "tree_search.hpp"
#undef ROBICP_ISA
#endif

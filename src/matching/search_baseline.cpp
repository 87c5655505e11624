// The searches compiled for the x86-64 baseline (SSE2): the copy every CPU runs (see kdtree.cpp's kernels()).
#define ROBICP_ISA baseline
#include "search_kernels.hpp"

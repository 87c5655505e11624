// The searches compiled for the baseline (SSE2 on x86-64, else or with ROBICP_PORTABLE_SEARCH plain C++): the
// copy every CPU runs (see kdtree.cpp's kernels()).
#define ROBICP_ISA baseline
#include "search_kernels.hpp"

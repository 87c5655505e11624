#pragma once
// Exact order statistics of float errors in linear time: radix selection and sorting on the floats' bit
// patterns mapped to order-preserving unsigned keys. Same answers as nth_element / sort (ties are equal
// values, so which copy is picked does not matter), several times faster on the 10^4-10^5 errors of an ICP
// iteration, where the medians of MAD run every iteration. No NaN in the input.
#include <cstddef>
#include <vector>

namespace robicp::select_detail {

// The k-th smallest (0-based, k < n) of v[0, n). `work` is a reusable buffer (it may be the vector holding v,
// which is then overwritten).
float kth_smallest(const float* v, std::size_t n, std::size_t k, std::vector<float>& work);

// The m smallest of v[0, n) in ascending order, into `out` (m <= n). `work` is a reusable buffer.
void smallest_sorted(const float* v, std::size_t n, std::size_t m, std::vector<float>& out, std::vector<float>& work);

}  // namespace robicp::select_detail

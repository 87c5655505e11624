#pragma once
// The weighted closed-form point-to-point step (Umeyama 1991), shared by the rigid and the similarity minimizer.
#include <string>

#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

// min sum w |s R p + t - q|^2 over R, t, and over s if `with_scale` (else s = 1 exactly). Degenerate cases as
// documented in point_to_point.hpp; the scale is 1 when the reading points coincide. `who` names the module in
// errors (non-finite input, out-of-range ids).
MinimizerResult procrustes_step(const MatchedPairs& pairs, double degeneracy_threshold, bool with_scale,
                                const std::string& who);

}  // namespace robicp

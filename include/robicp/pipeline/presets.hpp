#pragma once
// The 14 outlier filters of the paper's Table III by their names there, each with its one studied
// parameter, as a module name and raw parameters for Registry<OutlierFilter>::create (for the study).
//
//   name          module                       parameters (p = the value passed)
//   L2            NullOutlierFilter            -                         (p ignored)
//   L1            RobustOutlierFilter          robustFct=L1 scaleEstimator=none (p ignored)
//   Huber MAD     RobustOutlierFilter          robustFct=huber   tuning=p scaleEstimator=mad
//   Cauchy        RobustOutlierFilter          robustFct=cauchy  tuning=p scaleEstimator=none
//   Cauchy MAD    RobustOutlierFilter          robustFct=cauchy  tuning=p scaleEstimator=mad
//   Cauchy Berg   RobustOutlierFilter          robustFct=cauchy  tuning=p (= sigma*; k = 4.3040) scaleEstimator=berg
//   SC MAD        RobustOutlierFilter          robustFct=sc      tuning=p scaleEstimator=mad
//   GM MAD        RobustOutlierFilter          robustFct=gm      tuning=p scaleEstimator=mad
//   Welsch MAD    RobustOutlierFilter          robustFct=welsch  tuning=p scaleEstimator=mad
//   Tukey MAD     RobustOutlierFilter          robustFct=tukey   tuning=p scaleEstimator=mad
//   Student       RobustOutlierFilter          robustFct=student tuning=p scaleEstimator=none
//   Max. Dist.    MaxDistOutlierFilter         maxDist=p (m)
//   Trim          TrimmedDistOutlierFilter     ratio=p in (0, 1]
//   Var. Trim.    VarTrimmedDistOutlierFilter  minRatio=0.4 maxRatio=1 lambda=p   (the paper's bounds)
//   Median        TrimmedDistOutlierFilter     ratio=0.5 (p ignored; the paper's "Median filter", not in Table III)
// The paper does not set distanceType, so the robust filters keep libpointmatcher's default point2point.
#include <map>
#include <string>
#include <vector>

#include "robicp/pipeline/icp.hpp"

namespace robicp {

struct PaperFilter {
  std::string module;                         // e.g. "RobustOutlierFilter"
  std::map<std::string, std::string> params;  // raw, as a YAML config would give them
  std::string parameter;                      // which parameter p sets ("tuning", "ratio", ...; "" if none)
};

// The 14 names of Table III, in its order (without "Median").
const std::vector<std::string>& paper_filter_names();
// Throws ConfigError for an unknown name (listing the valid ones). p is written with enough digits to
// read back exactly; it is not range-checked here (Registry::create does that).
PaperFilter paper_filter(const std::string& name, double parameter);
// Table III's "All" parameter of a paper filter (the best median error over the three environments); NaN for
// L1, L2, Median and unknown names.
double paper_parameter(const std::string& name);
// `base` with its outlier stage replaced by the paper filter `name` at `parameter` (NaN: Table III's "All").
// Throws ConfigError for an unknown name or a parameter out of the module's range.
Pipeline paper_pipeline(Pipeline base, const std::string& name, double parameter);

}  // namespace robicp

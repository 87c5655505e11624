#pragma once
// The report's figures as PNG through gnuplot. Each writes <name>.dat and <name>.gp next to <name>.png in
// `dir` and returns the PNG's file name (relative to `dir`).
#include <string>
#include <utility>
#include <vector>

#include "robicp/study/report/aggregate.hpp"
#include "robicp/study/report/toy.hpp"
#include "robicp/support/gnuplot.hpp"

namespace robicp::study::report {

// Fig. 2: the all-environment median translation error against the parameter, one panel per
// parametrized filter, L1 and L2 as dashed lines, the flat valley shaded, each environment's best
// parameter marked on the curve. Empty string (no file) if no filter has a parameter.
std::string plot_fig2(const Table3& t, const std::string& dir, const Gnuplot& g);

// Fig. 3: box plots (quartiles, whiskers at the 5th and 95th percentiles, log axis) of the translation
// (mm) and rotation (deg) errors of every filter at its best parameter, one column per environment.
std::string plot_fig3(const Table3& t, const std::vector<Distribution>& d, const std::string& dir, const Gnuplot& g);

// Fig. 1: the toy's initial association and final registration (with `final_filter`), then the weight
// field w(e) around the reference of each (filter, parameter).
std::string plot_fig1(const Toy& toy, const std::pair<std::string, double>& final_filter,
                      const std::vector<std::pair<std::string, double>>& filters, const std::string& dir,
                      const Gnuplot& g);

// The axis label of a filter's parameter: "k", "σ* (m)", "overlap ratio f"...
std::string parameter_label(const std::string& filter);
// Whether the study samples the filter's parameter on a log scale (M-estimators, Student, Cauchy Berg).
bool log_sampled(const std::string& filter);

}  // namespace robicp::study::report

#pragma once
// Per-registration records and the summary table of one pair type (Markdown and CSV).
#include <cmath>
#include <string>
#include <vector>

#include "peers.hpp"

namespace peers {

struct Record {
  size_t row = 0;                   // index into the table's method rows
  size_t start = 0;                 // which (pair, start): the records of one start are compared pairwise
  double dt = 0, dtheta = 0;        // translation (m) and rotation (rad) error against the truth
  double seconds = 0;               // the registration call
  double filter_seconds = 0;        // robicp only: its reading filters for this start
  int iterations = -1;              // -1: the library does not say (Open3D)
};

struct Row {
  Method method;
  double t_median = 0, t_p90 = 0, r_median = 0, r_p90 = 0;  // mm, degrees
  double failure_rate = 0;                                  // error > 0.5 m or > 10 degrees
  double ms = 0, ms_with_filter = 0;                        // medians
  double iterations = NAN;                                  // median; NaN: the library does not say
  // Peer rows: this / robicp matched (same family), / robicp matched with its reading filters, / robicp
  // paper; 0 for robicp's rows.
  double ratio = 0, ratio_with_filter = 0, ratio_paper = 0;
  // Peer rows: robicp matched's translation error against this row's on the same starts (a tie: within
  // 0.1 mm), and the one-sided sign test's p that robicp is worse (small: robicp worse, not by chance).
  size_t robicp_better = 0, robicp_worse = 0, ties = 0;
  double p_robicp_worse = 1;
  size_t n = 0;
};

std::vector<Row> summarise(const std::vector<Method>& methods, const std::vector<Record>& records);
std::string markdown(const std::string& title, const std::vector<Row>& rows);
std::string csv(const std::vector<Row>& rows);

}  // namespace peers

#pragma once
// A progress bar for long work: done / total, rate and ETA, redrawn at most a few times per second.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace robicp {

class Progress {
 public:
  // `already` counts work done by an earlier run (shown, but not in the rate).
  Progress(std::string label, std::int64_t total, std::int64_t already = 0, std::FILE* out = stderr);
  void add(std::int64_t n = 1);
  void finish();
  // Shows the time left of a limit of `seconds` from the start (a time budget).
  void set_time_limit(double seconds) { time_limit_ = seconds; }
  // "1234/5678 (21.7%) 12.3/s ETA 5m07s", then " | 3m10s left" with a time limit
  std::string line() const;

 private:
  void draw(bool force);
  std::string label_;
  std::int64_t total_, already_, done_ = 0;
  std::FILE* out_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  double time_limit_ = -1;
};

}  // namespace robicp

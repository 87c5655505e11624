#include "robicp/tune/budget.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "robicp/error.hpp"

namespace robicp::tune {

std::string Budget::text() const {
  if (!is_time) return std::to_string(registrations) + " registrations";
  char buf[32];
  const long t = std::lround(seconds);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", t / 3600, (t / 60) % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

Budget parse_budget(const std::string& text) {
  const auto bad = [&] {
    return Error("bad --budget '" + text + "'; expected a time (90s, 10m, 1h) or a number of registrations (2000)");
  };
  if (text.empty()) throw bad();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit(end);
  if (end == text.c_str() || !(v > 0) || !std::isfinite(v)) throw bad();
  Budget b;
  if (unit.empty()) {
    if (v != std::floor(v)) throw bad();
    b.is_time = false;
    b.registrations = static_cast<std::int64_t>(v);
    return b;
  }
  const double scale = unit == "s" ? 1 : unit == "m" || unit == "min" ? 60 : unit == "h" ? 3600 : 0;
  if (scale == 0) throw bad();
  b.seconds = v * scale;
  return b;
}

std::int64_t Cost::registrations_in(double seconds) const {
  const double room = seconds - overhead_seconds;
  if (!(room > 0) || !(seconds_per_registration > 0)) return 0;
  return static_cast<std::int64_t>(room / seconds_per_registration);
}

std::int64_t StageSize::jobs(int configs, int sequence_sources, int pair_sources) const {
  return static_cast<std::int64_t>(configs) * perturbations * (static_cast<std::int64_t>(sequence_sources) * pairs + pair_sources);
}

int perturbations_for(std::int64_t registrations, int configs, int total_pairs) {
  const std::int64_t per = static_cast<std::int64_t>(std::max(1, configs)) * std::max(1, total_pairs);
  return static_cast<int>(std::clamp<std::int64_t>(registrations / per, 1, 128));
}

StageSize size_stage(std::int64_t registrations, int configs, int sequence_sources, int pair_sources) {
  StageSize s;
  const std::int64_t units = registrations / std::max(1, configs);  // pairs x perturbations
  for (int p = 12; p >= 1 && sequence_sources > 0; --p)
    if (units / (static_cast<std::int64_t>(sequence_sources) * p + pair_sources) >= 4 || p == 1) {
      s.pairs = p;
      break;
    }
  s.perturbations = perturbations_for(registrations, configs, sequence_sources * s.pairs + pair_sources);
  return s;
}

}  // namespace robicp::tune

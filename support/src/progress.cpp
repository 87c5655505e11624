#include "robicp/support/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace robicp {

namespace {
std::string duration_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, std::int64_t total, std::int64_t already, std::FILE* out)
    : label_(std::move(label)), total_(total), already_(already), out_(out), tty_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

std::string Progress::line() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::int64_t done = already_ + done_;
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  const double pct = total_ > 0 ? 100.0 * done / total_ : 100.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%lld/%lld (%.1f%%) %.1f/s ETA %s", static_cast<long long>(done),
                static_cast<long long>(total_), pct, rate,
                rate > 0 ? duration_text((total_ - done) / rate).c_str() : "?");
  if (time_limit_ >= 0) return buf + (" | " + duration_text(std::max(0.0, time_limit_ - elapsed)) + " left");
  return buf;
}

void Progress::add(std::int64_t n) {
  done_ += n;
  draw(false);
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  // A terminal gets a redrawn bar; a log gets a line every 10 s.
  const double every = tty_ ? 0.2 : 10.0;
  if (!force && std::chrono::duration<double>(now - last_draw_).count() < every) return;
  last_draw_ = now;
  if (tty_) {
    const int width = 30;
    const double f = total_ > 0 ? std::min(1.0, double(already_ + done_) / total_) : 1.0;
    const int fill = static_cast<int>(f * width);
    std::fprintf(out_, "\r%s [%s%s] %s", label_.c_str(), std::string(fill, '#').c_str(),
                 std::string(width - fill, '-').c_str(), line().c_str());
  } else {
    std::fprintf(out_, "%s %s\n", label_.c_str(), line().c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  draw(true);
  if (tty_) std::fprintf(out_, "\n");
}

}  // namespace robicp

#include "apps/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace surf2d::app {

Progress::Progress(std::string label, std::string unit, long long total, Mode mode, double delay)
    : label_(std::move(label)), unit_(std::move(unit)), total_(std::max(0LL, total)), mode_(mode), delay_(delay),
      start_(std::chrono::steady_clock::now()), created_(start_) {
  if (mode_ == Mode::Auto) mode_ = ::isatty(STDERR_FILENO) ? Mode::Terminal : Mode::Lines;
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == Mode::Terminal) draw(false);
}

Progress::~Progress() { finish(); }

void Progress::stage(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = what;
  if (mode_ == Mode::Terminal) draw(false, /*stage_changed=*/true);
}

void Progress::step(bool failed) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (failed) ++failed_;
  draw(false);
}

void Progress::advance(long long n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = std::min(total_, done_ + std::max(0LL, n));
  draw(false);
}

void Progress::restart(const std::string& what, long long total) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = what;
  total_ = std::max(0LL, total);
  done_ = 0;
  last_decile_ = -1;
  start_ = std::chrono::steady_clock::now();
  // a new stage is shown at once (plain lines: its 0 % line), so that a long
  // stage of few units is not silent until it ends
  draw(false, /*stage_changed=*/true);
}

void Progress::note(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == Mode::Quiet) {
    std::fprintf(stderr, "%s\n", line.c_str());
    return;
  }
  if (mode_ == Mode::Terminal && drawn_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", line.c_str());
  if (mode_ == Mode::Terminal) draw(false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(true);
}

long long Progress::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}
long long Progress::failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failed_;
}

std::string Progress::rate_text(double rate) const {
  char b[32];
  std::snprintf(b, sizeof b, rate >= 10 ? "%.0f/s" : rate >= 1 ? "%.1f/s" : "%.2f/s", rate);
  return b;
}

std::string Progress::left_text(double s) const {
  char b[40];
  const long long t = static_cast<long long>(s + 0.5);
  if (mode_ != Mode::Terminal)
    std::snprintf(b, sizeof b, "%lld s left", t);
  else if (t >= 3600)
    std::snprintf(b, sizeof b, "%lld:%02lld:%02lld left", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%lld:%02lld left", t / 60, t % 60);
  return b;
}

void Progress::draw(bool final, bool stage_changed) {
  if (mode_ == Mode::Quiet) return;
  const auto now = std::chrono::steady_clock::now();
  if (!shown_) {
    // Before the delay nothing is shown; a job that ends sooner shows nothing.
    if (std::chrono::duration<double>(now - created_).count() < delay_) return;
    shown_ = true;
  }
  // A terminal line is redrawn at most 10 times a second (workers report
  // often), but a new stage is always shown, however fast the machine.
  if (mode_ == Mode::Terminal && !final && !stage_changed && drawn_ && now - last_draw_ < std::chrono::milliseconds(100))
    return;
  last_draw_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double total_secs = std::chrono::duration<double>(now - created_).count();
  const double rate = secs > 0 ? done_ / secs : 0;
  const int pct = total_ > 0 ? static_cast<int>(100 * done_ / total_) : 100;
  const bool counted = !unit_.empty();  // else: percent only
  std::ostringstream os;
  if (mode_ == Mode::Terminal) {
    constexpr int kWidth = 24;
    const int fill = total_ > 0 ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    os << "\r\033[K" << label_ << ": [" << std::string(fill, '#') << std::string(kWidth - fill, '.') << "] ";
    if (counted) os << done_ << "/" << total_ << " " << unit_ << "  ";
    os << pct << "%";
    if (done_ > 0 && secs > 0) {
      if (counted) os << "  " << rate_text(rate);
      if (!final && done_ < total_) os << "  " << left_text((total_ - done_) / rate);
    }
    if (failed_ > 0) os << "  " << failed_ << " failed";
    if (!final && !stage_.empty()) os << "  " << stage_;
    if (final) os << "  (" << static_cast<long long>(total_secs + 0.5) << " s)\n";
    std::fputs(os.str().c_str(), stderr);
    std::fflush(stderr);
    drawn_ = !final;
    return;
  }
  // plain lines: every 10 %, and the final one
  const int decile = total_ > 0 ? static_cast<int>(10 * done_ / total_) : 10;
  if (!final && !(stage_changed && done_ == 0) && (decile == last_decile_ || done_ == 0 || done_ == total_)) return;
  if (final && last_decile_ == 10 && done_ == total_) return;
  last_decile_ = final ? 10 : decile;
  os << label_ << ": ";
  if (counted) os << done_ << "/" << total_ << " " << unit_ << " (" << pct << "%)";
  else os << pct << "%";
  if (!final && !stage_.empty()) os << " " << stage_;
  if (done_ > 0 && secs > 0) {
    if (counted) os << ", " << rate_text(rate);
    if (!final && done_ < total_) os << ", " << left_text((total_ - done_) / rate);
  }
  if (failed_ > 0) os << ", " << failed_ << " failed";
  if (final) os << ", " << static_cast<long long>(total_secs + 0.5) << " s";
  os << "\n";
  std::fputs(os.str().c_str(), stderr);
}

}  // namespace surf2d::app

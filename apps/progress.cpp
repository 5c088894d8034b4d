#include "apps/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace surf2d::app {

Progress::Progress(std::string label, std::string unit, long long total, Mode mode)
    : label_(std::move(label)), unit_(std::move(unit)), total_(std::max(0LL, total)), mode_(mode),
      start_(std::chrono::steady_clock::now()) {
  if (mode_ == Mode::Auto) mode_ = ::isatty(STDERR_FILENO) ? Mode::Terminal : Mode::Lines;
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == Mode::Terminal) draw(false);
}

Progress::~Progress() { finish(); }

void Progress::stage(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = what;
  if (mode_ == Mode::Terminal) draw(false);
}

void Progress::step(bool failed) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (failed) ++failed_;
  draw(false);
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

void Progress::draw(bool final) {
  if (mode_ == Mode::Quiet) return;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? done_ / secs : 0;
  const int pct = total_ > 0 ? static_cast<int>(100 * done_ / total_) : 100;
  std::ostringstream os;
  if (mode_ == Mode::Terminal) {
    constexpr int kWidth = 24;
    const int fill = total_ > 0 ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    os << "\r\033[K" << label_ << ": [" << std::string(fill, '#') << std::string(kWidth - fill, '.') << "] " << done_
       << "/" << total_ << " " << unit_ << "  " << pct << "%";
    if (done_ > 0 && secs > 0) {
      os << "  " << rate_text(rate);
      if (!final && done_ < total_) os << "  " << left_text((total_ - done_) / rate);
    }
    if (failed_ > 0) os << "  " << failed_ << " failed";
    if (!final && !stage_.empty()) os << "  " << stage_;
    if (final) os << "  (" << static_cast<long long>(secs + 0.5) << " s)\n";
    std::fputs(os.str().c_str(), stderr);
    std::fflush(stderr);
    drawn_ = !final;
    return;
  }
  // plain lines: every 10 %, and the final one
  const int decile = total_ > 0 ? static_cast<int>(10 * done_ / total_) : 10;
  if (!final && (decile == last_decile_ || done_ == 0 || done_ == total_)) return;
  if (final && last_decile_ == 10 && done_ == total_) return;
  last_decile_ = final ? 10 : decile;
  os << label_ << ": " << done_ << "/" << total_ << " " << unit_ << " (" << pct << "%)";
  if (done_ > 0 && secs > 0) {
    os << ", " << rate_text(rate);
    if (!final && done_ < total_) os << ", " << left_text((total_ - done_) / rate);
  }
  if (failed_ > 0) os << ", " << failed_ << " failed";
  if (final) os << ", " << static_cast<long long>(secs + 0.5) << " s";
  os << "\n";
  std::fputs(os.str().c_str(), stderr);
}

}  // namespace surf2d::app

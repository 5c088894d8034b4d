#include "apps/command_progress.h"

#include <cstdlib>

namespace surf2d::app {

Progress::Mode progress_mode(bool quiet) {
  if (quiet) return Progress::Mode::Quiet;
  const char* env = std::getenv("SURF2D_PROGRESS");
  const std::string v = env ? env : "";
  if (v == "off" || v == "0" || v == "quiet") return Progress::Mode::Quiet;
  if (v == "bar") return Progress::Mode::Terminal;
  if (v == "lines") return Progress::Mode::Lines;
  return Progress::Mode::Auto;
}

double progress_delay() {
  const char* env = std::getenv("SURF2D_PROGRESS_DELAY");
  if (!env) return kProgressDelay;
  char* end = nullptr;
  const double d = std::strtod(env, &end);
  return end != env && *end == 0 && d >= 0 && d < 1e6 ? d : kProgressDelay;
}

CommandProgress::CommandProgress(const std::string& label, bool quiet)
    : progress_(std::make_unique<Progress>(label, "", 0, progress_mode(quiet), progress_delay())) {
  previous_ = set_progress_sink(this);
}

CommandProgress::~CommandProgress() {
  set_progress_sink(previous_);
  progress_->finish();
}

void CommandProgress::begin(const std::string& what, long long total) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = 0;
  progress_->restart(what, total);
}

void CommandProgress::update(long long done) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done <= done_) return;
  progress_->advance(done - done_);
  done_ = done;
}

}  // namespace surf2d::app

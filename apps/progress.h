#pragma once
// A small progress display for long jobs (batch mode and anything else that
// counts work items), on stderr:
//   on a terminal:  one line redrawn in place,
//     "surf2d cornsweet: [########......] 12/40 images  30%  2.4/s  0:11 left"
//   otherwise (a log, a pipe): a plain line every 10 % (and at the end),
//     "surf2d cornsweet: 12/40 images (30%), 2.4/s, 11 s left"
//   quiet: nothing.
// With a delay, nothing until it has passed (a short job prints nothing); a
// job of several stages (restart()) shows the current one. Without a unit
// only the percentage is shown ("surf2d render: [####....] 30%  refining").
// Thread-safe: workers call step() concurrently. Messages printed through
// note() do not tangle with the bar (it is cleared and redrawn).
#include <chrono>
#include <mutex>
#include <string>

namespace surf2d::app {

class Progress {
 public:
  enum class Mode { Auto, Terminal, Lines, Quiet };
  /// `label` starts every line ("surf2d cornsweet"), `unit` names the items
  /// ("images"). Auto: Terminal when stderr is a terminal, else Lines.
  /// `delay` (seconds): nothing is shown before it has passed, and a job that
  /// ends sooner prints nothing at all (short commands stay silent).
  Progress(std::string label, std::string unit, long long total, Mode mode = Mode::Auto, double delay = 0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets the current stage shown after the count (e.g. a file name).
  void stage(const std::string& what);
  /// One more item done (failed or not).
  void step(bool failed = false);
  /// `n` more items done (n >= 0).
  void advance(long long n);
  /// A new stage of a job with several (refining, then rasterising): shows
  /// `what`, counts 0 of `total` again and restarts the rate and time-left
  /// estimate (not the delay).
  void restart(const std::string& what, long long total);
  /// Prints a line (a warning, a failure) above the bar.
  void note(const std::string& line);
  /// Final line; also called by the destructor.
  void finish();

  long long done() const;
  long long failed() const;

 private:
  void draw(bool final, bool stage_changed = false);  // (a stage change bypasses the redraw throttle)
  std::string rate_text(double rate) const;
  std::string left_text(double seconds) const;

  std::string label_, unit_, stage_;
  long long total_ = 0, done_ = 0, failed_ = 0;
  Mode mode_;
  int last_decile_ = -1;
  bool finished_ = false, drawn_ = false;
  bool shown_ = false;  ///< anything printed yet (the delay has passed)
  double delay_ = 0;
  std::chrono::steady_clock::time_point start_, created_, last_draw_;
  mutable std::mutex mutex_;
};

}  // namespace surf2d::app

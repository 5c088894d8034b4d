#pragma once
// A small progress display for long jobs (batch mode and anything else that
// counts work items), on stderr:
//   on a terminal:  one line redrawn in place,
//     "surf2d cornsweet: [########......] 12/40 images  30%  2.4/s  0:11 left"
//   otherwise (a log, a pipe): a plain line every 10 % (and at the end),
//     "surf2d cornsweet: 12/40 images (30%), 2.4/s, 11 s left"
//   quiet: nothing.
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
  Progress(std::string label, std::string unit, long long total, Mode mode = Mode::Auto);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets the current stage shown after the count (e.g. a file name).
  void stage(const std::string& what);
  /// One more item done (failed or not).
  void step(bool failed = false);
  /// Prints a line (a warning, a failure) above the bar.
  void note(const std::string& line);
  /// Final line; also called by the destructor.
  void finish();

  long long done() const;
  long long failed() const;

 private:
  void draw(bool final);
  std::string rate_text(double rate) const;
  std::string left_text(double seconds) const;

  std::string label_, unit_, stage_;
  long long total_ = 0, done_ = 0, failed_ = 0;
  Mode mode_;
  int last_decile_ = -1;
  bool finished_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
};

}  // namespace surf2d::app

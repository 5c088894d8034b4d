#pragma once
// The progress of a running `surf2d` command on stderr: the library's stages
// (core/progress.h: refining level k of n, rasterising, writing the PNG) shown
// by apps/progress.h, after one second of work (a short command prints
// nothing): a bar redrawn in place on a terminal, else a plain line when a
// stage begins and every 10 % of it. -q/--quiet, or SURF2D_PROGRESS=off, silences it;
// SURF2D_PROGRESS=bar or =lines chooses the form (e.g. lines in a terminal
// that logs). SURF2D_PROGRESS_DELAY sets the delay.
#include <memory>
#include <mutex>
#include <string>

#include "apps/progress.h"
#include "core/progress.h"

namespace surf2d::app {

/// Seconds of work before any progress is shown.
inline constexpr double kProgressDelay = 1.0;

class CommandProgress final : public ProgressSink {
 public:
  /// Installs itself as the process's sink; `label` starts every line.
  CommandProgress(const std::string& label, bool quiet);
  /// Prints the final line (when anything was shown) and uninstalls.
  ~CommandProgress() override;
  void begin(const std::string& what, long long total) override;
  void update(long long done) override;

 private:
  std::unique_ptr<Progress> progress_;
  std::mutex mutex_;
  long long done_ = 0;
  ProgressSink* previous_ = nullptr;
};

/// The display mode from `quiet` and SURF2D_PROGRESS (off, bar, lines;
/// anything else: automatic).
Progress::Mode progress_mode(bool quiet);
/// kProgressDelay, or SURF2D_PROGRESS_DELAY (seconds; tests use 0 so that
/// what is shown does not depend on the machine's speed).
double progress_delay();

}  // namespace surf2d::app

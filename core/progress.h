#pragma once
// Progress of long library computations (refinement, rasterisation, PNG
// encoding), for whatever display the program installs: the `surf2d` command
// shows a bar or plain lines on stderr (apps/progress.h); a library user may
// install their own sink, or none.
//
// The library opens a stage with ProgressStage (a name and the number of work
// units it will do) and adds units as they complete, from any thread. With
// no sink installed a stage costs one relaxed atomic load and each add() one
// branch; with a sink, add() is an atomic add plus a call at most every
// 1/256 of the stage. Process-wide: one sink at a time (set_progress_sink).
#include <atomic>
#include <string>

namespace surf2d {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// A stage begins: `what` ("refining level 3 of 5"), `total` units.
  virtual void begin(const std::string& what, long long total) = 0;
  /// `done` of the current stage's units are done (monotonic); any thread.
  virtual void update(long long done) = 0;
};

/// Installs `sink` (nullptr: none); returns the previous one.
ProgressSink* set_progress_sink(ProgressSink* sink);
ProgressSink* progress_sink();

/// One stage of work, reported to the installed sink (if any). While it is
/// open it is the current stage: progress_add() (from loops that do not know
/// their caller) adds to it. Stages do not nest: a new one replaces the
/// current one until it closes.
class ProgressStage {
 public:
  ProgressStage(const std::string& what, long long total);
  ~ProgressStage();
  ProgressStage(const ProgressStage&) = delete;
  ProgressStage& operator=(const ProgressStage&) = delete;
  /// `n` more units done; thread-safe.
  void add(long long n) {
    if (!sink_) return;
    const long long before = done_.fetch_add(n, std::memory_order_relaxed);
    if ((before + n) / step_ != before / step_) sink_->update(before + n);
  }

 private:
  ProgressSink* sink_;
  ProgressStage* previous_ = nullptr;
  long long step_ = 1;
  std::atomic<long long> done_{0};
};

/// Adds `n` units to the current stage; nothing when there is none (no sink).
void progress_add(long long n);

}  // namespace surf2d

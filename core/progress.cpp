#include "core/progress.h"

#include <algorithm>

namespace surf2d {
namespace {
std::atomic<ProgressSink*> g_sink{nullptr};
std::atomic<ProgressStage*> g_stage{nullptr};
}  // namespace

ProgressSink* set_progress_sink(ProgressSink* sink) { return g_sink.exchange(sink); }
ProgressSink* progress_sink() { return g_sink.load(std::memory_order_relaxed); }

ProgressStage::ProgressStage(const std::string& what, long long total)
    : sink_(progress_sink()), step_(std::max(1LL, total / 256)) {
  if (!sink_) return;
  sink_->begin(what, total);
  previous_ = g_stage.exchange(this);
}

ProgressStage::~ProgressStage() {
  if (sink_) g_stage.store(previous_);
}

void progress_add(long long n) {
  if (ProgressStage* s = g_stage.load(std::memory_order_relaxed)) s->add(n);
}

}  // namespace surf2d

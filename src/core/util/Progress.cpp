#include "util/Progress.h"

#include <algorithm>

namespace hepatica {

void Progress::report(double fraction, const std::string& message) {
  check();
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (parent_) {
    parent_->report(begin_ + fraction * (end_ - begin_), message);
    return;
  }
  if (callback_) callback_(fraction, message);
}

// Walks up every level: a sub of a sub must see a cancel of the root.
void Progress::check() const {
  for (const Progress* p = this; p; p = p->parent_)
    if (p->isCancelled()) throw Cancelled();
}

Progress Progress::sub(double begin, double end) {
  return Progress(this, begin, end);
}

void ProgressCounter::done(size_t items) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += items;
  progress_.report(double(done_) / double(total_), message_);
}

Progress& noProgress() {
  thread_local Progress none;
  return none;
}

} // namespace hepatica

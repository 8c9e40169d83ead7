#pragma once
// Progress reporting and cooperative cancellation for long computations.
// Core algorithms take a Progress& and call step()/check(); the GUI runs them
// on a worker thread and the CLI prints to stderr.
#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>

namespace hepatica {

/// Thrown by Progress::check() when the user cancelled; callers leave the
/// scene untouched because results are only applied after success.
class Cancelled : public std::runtime_error {
public:
  Cancelled() : std::runtime_error("operation cancelled") {}
};

class Progress {
public:
  using Callback = std::function<void(double fraction, const std::string& message)>;

  Progress() = default;
  explicit Progress(Callback cb) : callback_(std::move(cb)) {}

  /// Reports a fraction in [0, 1] and throws Cancelled when cancellation was requested.
  void report(double fraction, const std::string& message = {});
  /// Throws Cancelled when cancellation was requested.
  void check() const;

  void cancel() { cancelled_.store(true); }
  bool isCancelled() const { return cancelled_.load(); }

  /// A view onto [begin, end] of this progress, for sub-steps of a pipeline.
  Progress sub(double begin, double end);

private:
  Progress(Progress* parent, double begin, double end) : parent_(parent), begin_(begin), end_(end) {}
  Callback callback_;
  std::atomic<bool> cancelled_{false};
  Progress* parent_ = nullptr;
  double begin_ = 0.0, end_ = 1.0;
};

/// Counts finished items of a loop (slices, iterations) from any worker
/// thread and reports done/total on `progress`; the reports are serialised,
/// so the callback needs no locking. done() throws Cancelled in the worker
/// that calls it after cancellation, so a cancelled loop stops within one
/// item per thread.
class ProgressCounter {
public:
  ProgressCounter(Progress& progress, size_t total, std::string message = {})
      : progress_(progress), total_(total ? total : 1), message_(std::move(message)) {}
  void done(size_t items = 1);

private:
  Progress& progress_;
  size_t total_, done_ = 0;
  std::string message_;
  std::mutex mutex_;
};

/// A Progress that does nothing, for callers that do not care.
Progress& noProgress();

} // namespace hepatica

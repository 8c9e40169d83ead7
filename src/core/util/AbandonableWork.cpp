#include "util/AbandonableWork.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

namespace hepatica {

namespace {

struct WorkState {
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  std::exception_ptr error;
};

// The last abandoned work, so that the next call can wait for it.
std::mutex abandonedMutex;
std::shared_ptr<WorkState> abandoned;

// Returns when the work has ended; throws Cancelled first if cancellation is
// requested. 20 ms between polls: a Cancel press feels immediate.
void waitPolling(WorkState& state, const Progress& progress) {
  std::unique_lock<std::mutex> lock(state.mutex);
  while (!state.ended.wait_for(lock, std::chrono::milliseconds(20), [&] { return state.done; })) {
    lock.unlock();
    progress.check();
    lock.lock();
  }
}

} // namespace

void runAbandonable(std::function<void()> work, const Progress& progress) {
  std::shared_ptr<WorkState> previous;
  {
    std::lock_guard<std::mutex> lock(abandonedMutex);
    previous = abandoned;
  }
  if (previous) waitPolling(*previous, progress);
  progress.check();

  auto state = std::make_shared<WorkState>();
  std::thread([state, work = std::move(work)]() mutable {
    std::exception_ptr error;
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    work = nullptr;  // free what the work holds before saying it ended
    std::lock_guard<std::mutex> lock(state->mutex);
    state->error = error;
    state->done = true;
    state->ended.notify_all();
  }).detach();

  try {
    waitPolling(*state, progress);
  } catch (const Cancelled&) {
    std::lock_guard<std::mutex> lock(abandonedMutex);
    abandoned = state;
    throw;
  }
  if (state->error) std::rethrow_exception(state->error);
}

} // namespace hepatica

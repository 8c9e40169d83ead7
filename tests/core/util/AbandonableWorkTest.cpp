// runAbandonable: a blocking computation made cancellable from the caller's
// side. The works below block on a gate the test opens, so the order of
// events is fixed by the test, not by timing luck; the only timing asserted
// is a generous bound on how soon Cancel returns.
#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "util/AbandonableWork.h"

using namespace hepatica;
using namespace std::chrono_literals;

namespace {

// A work that waits until the gate opens, then marks itself finished.
struct GatedWork {
  std::shared_ptr<std::promise<void>> gate = std::make_shared<std::promise<void>>();
  std::shared_future<void> opened = gate->get_future().share();
  std::shared_ptr<std::atomic<bool>> started = std::make_shared<std::atomic<bool>>(false);
  std::shared_ptr<std::atomic<bool>> finished = std::make_shared<std::atomic<bool>>(false);

  std::function<void()> work() const {
    return [opened = opened, started = started, finished = finished] {
      *started = true;
      opened.wait();
      *finished = true;
    };
  }
  void open() const { gate->set_value(); }
};

bool eventually(const std::atomic<bool>& flag) {
  for (int i = 0; i < 500 && !flag; ++i) std::this_thread::sleep_for(10ms);
  return flag;
}

// Presses Cancel once `work` has started (join the thread after the call returns).
std::thread cancelOnceStarted(const GatedWork& work, Progress& progress) {
  return std::thread([&work, &progress] {
    EXPECT_TRUE(eventually(*work.started));
    progress.cancel();
  });
}

} // namespace

TEST(AbandonableWork, ReturnsWhenTheWorkHasEndedWithItsResult) {
  auto result = std::make_shared<int>(0);
  runAbandonable([result] { *result = 42; }, noProgress());
  EXPECT_EQ(*result, 42);
}

TEST(AbandonableWork, RethrowsWhatTheWorkThrew) {
  EXPECT_THROW(runAbandonable([] { throw std::length_error("graph too large"); }, noProgress()),
               std::length_error);
}

TEST(AbandonableWork, AlreadyCancelledDoesNotStartTheWork) {
  Progress progress;
  progress.cancel();
  auto ran = std::make_shared<std::atomic<bool>>(false);
  EXPECT_THROW(runAbandonable([ran] { *ran = true; }, progress), Cancelled);
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(*ran);
}

TEST(AbandonableWork, CancelReturnsAtOnceAndTheWorkRunsOnToItsEnd) {
  GatedWork blocked;
  Progress progress;
  std::thread presser = cancelOnceStarted(blocked, progress);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(runAbandonable(blocked.work(), progress), Cancelled);
  presser.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);  // the work is still blocked: it did not wait for it
  EXPECT_FALSE(*blocked.finished);
  blocked.open();
  EXPECT_TRUE(eventually(*blocked.finished));
}

TEST(AbandonableWork, ANewCallWaitsForTheAbandonedWorkAndCanBeCancelledWhileWaiting) {
  GatedWork first;
  Progress cancelFirst;
  std::thread presser = cancelOnceStarted(first, cancelFirst);
  EXPECT_THROW(runAbandonable(first.work(), cancelFirst), Cancelled);
  presser.join();

  // While the abandoned work runs, a second call does not start its own.
  auto secondStarted = std::make_shared<std::atomic<bool>>(false);
  Progress cancelWaiting;
  std::thread waiter([&] { EXPECT_THROW(runAbandonable([secondStarted] { *secondStarted = true; }, cancelWaiting), Cancelled); });
  std::this_thread::sleep_for(100ms);
  cancelWaiting.cancel();
  waiter.join();
  EXPECT_FALSE(*secondStarted);

  // A third call starts only once the abandoned work has ended.
  auto thirdRan = std::make_shared<std::atomic<bool>>(false);
  auto firstFinishedBeforeThird = std::make_shared<std::atomic<bool>>(false);
  std::thread third([&, finished = first.finished] {
    runAbandonable([thirdRan, finished, firstFinishedBeforeThird] {
      *firstFinishedBeforeThird = finished->load();
      *thirdRan = true;
    }, noProgress());
  });
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(*thirdRan);
  first.open();
  third.join();
  EXPECT_TRUE(*thirdRan);
  EXPECT_TRUE(*firstFinishedBeforeThird);
}

#include <atomic>
#include <thread>

#include <QSignalSpy>
#include <QThread>
#include <gtest/gtest.h>

#include "shell/TaskRunner.h"

using namespace hepatica;

TEST(TaskRunner, AppliesTheResultOnTheGuiThreadAfterSuccess) {
  TaskRunner runner;
  QSignalSpy finished(&runner, &TaskRunner::finished);
  QSignalSpy progress(&runner, &TaskRunner::progressChanged);
  Qt::HANDLE workerThread = nullptr, applyThread = nullptr;
  int value = 0;
  ASSERT_TRUE(runner.run("compute", [&](Progress& p) {
    workerThread = QThread::currentThreadId();
    for (int i = 0; i <= 10; ++i) p.report(i / 10.0, "step");
    return TaskRunner::Apply([&] {
      applyThread = QThread::currentThreadId();
      value = 42;
    });
  }));
  EXPECT_TRUE(runner.busy());
  runner.waitForFinished();
  ASSERT_EQ(finished.count(), 1);
  EXPECT_TRUE(finished.at(0).at(0).toBool());
  EXPECT_EQ(value, 42);
  EXPECT_NE(workerThread, QThread::currentThreadId());
  EXPECT_EQ(applyThread, QThread::currentThreadId());
  EXPECT_GE(progress.count(), 2);
}

TEST(TaskRunner, FailureReportsTheMessageAndAppliesNothing) {
  TaskRunner runner;
  QSignalSpy finished(&runner, &TaskRunner::finished);
  bool applied = false;
  runner.run("fail", [&](Progress&) -> TaskRunner::Apply {
    throw std::runtime_error("/data/ct.nii: truncated file");
  });
  runner.waitForFinished();
  ASSERT_EQ(finished.count(), 1);
  EXPECT_FALSE(finished.at(0).at(0).toBool());
  EXPECT_EQ(finished.at(0).at(2).toString(), "/data/ct.nii: truncated file");
  EXPECT_FALSE(applied);
  EXPECT_FALSE(runner.busy());
}

TEST(TaskRunner, CancelStopsTheWorkAndDropsTheResult) {
  TaskRunner runner;
  QSignalSpy finished(&runner, &TaskRunner::finished);
  std::atomic<bool> started{false};
  bool applied = false;
  runner.run("long", [&](Progress& p) {
    started = true;
    for (int i = 0; i < 100000; ++i) {
      p.report(i / 100000.0);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    return TaskRunner::Apply([&] { applied = true; });
  });
  while (!started) QThread::msleep(1);
  runner.cancel();
  runner.waitForFinished();
  ASSERT_EQ(finished.count(), 1);
  EXPECT_FALSE(finished.at(0).at(0).toBool());
  EXPECT_EQ(finished.at(0).at(2).toString(), "cancelled");
  EXPECT_FALSE(applied);
}

TEST(TaskRunner, RefusesASecondTaskWhileBusy) {
  TaskRunner runner;
  std::atomic<bool> release{false};
  runner.run("first", [&](Progress&) {
    while (!release) QThread::msleep(1);
    return TaskRunner::Apply();
  });
  EXPECT_FALSE(runner.run("second", [](Progress&) { return TaskRunner::Apply(); }));
  release = true;
  runner.waitForFinished();
  EXPECT_TRUE(runner.run("third", [](Progress&) { return TaskRunner::Apply(); }));
  runner.waitForFinished();
}

#include "shell/TaskRunner.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QMetaObject>
#include <QPointer>
#include <QThread>

namespace hepatica {

TaskRunner::TaskRunner(QObject* parent) : QObject(parent) {}

TaskRunner::~TaskRunner() {
  cancel();
  waitForFinished();
}

bool TaskRunner::run(const QString& title, Work work) {
  if (busy_) return false;
  busy_ = true;
  title_ = title;
  QPointer<TaskRunner> self(this);
  // Progress callbacks come from the worker: hop to the GUI thread, and
  // throttle so a fast loop cannot flood the event queue.
  auto lastReport = std::make_shared<double>(-1.0);
  progress_ = std::make_shared<Progress>([self, lastReport](double f, const std::string& msg) {
    if (f - *lastReport < 0.005 && f < 1.0) return;
    *lastReport = f;
    QString text = QString::fromStdString(msg);
    QMetaObject::invokeMethod(self, [self, f, text] { if (self) emit self->progressChanged(f, text); },
                              Qt::QueuedConnection);
  });
  emit started(title);
  std::shared_ptr<Progress> progress = progress_;
  QThread* thread = QThread::create([self, work = std::move(work), progress] {
    bool ok = false;
    QString message;
    Apply apply;
    try {
      apply = work(*progress);
      ok = true;
    } catch (const Cancelled&) {
      message = QObject::tr("cancelled");
    } catch (const std::exception& e) {
      message = QString::fromStdString(e.what());
    } catch (...) {
      message = QObject::tr("unknown error");
    }
    QMetaObject::invokeMethod(self, [self, ok, message, apply] { if (self) self->complete(ok, message, apply); },
                              Qt::QueuedConnection);
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  thread->start();
  return true;
}

void TaskRunner::complete(bool ok, const QString& message, Apply apply) {
  QString finalMessage = message;
  if (ok && progress_ && progress_->isCancelled()) {
    ok = false; // cancelled after the work finished: still drop the result
    finalMessage = tr("cancelled");
  }
  if (ok && apply) {
    try {
      apply();
    } catch (const std::exception& e) {
      ok = false;
      finalMessage = QString::fromStdString(e.what());
    }
  }
  busy_ = false;
  QString title = title_;
  title_.clear();
  progress_.reset();
  emit finished(ok, title, finalMessage);
}

void TaskRunner::cancel() {
  if (progress_) progress_->cancel();
}

void TaskRunner::waitForFinished() {
  while (busy_) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(2);
  }
}

} // namespace hepatica

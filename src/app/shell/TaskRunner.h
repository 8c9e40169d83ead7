#pragma once
// Runs long operations off the GUI thread with progress and cancellation.
//
// The work function computes on a worker thread and returns an "apply"
// closure that runs on the GUI thread only when the work succeeded, so a
// cancelled or failed operation leaves the scene exactly as it was.
#include <functional>
#include <memory>

#include <QObject>
#include <QString>

#include "util/Progress.h"

namespace hepatica {

class TaskRunner : public QObject {
  Q_OBJECT
public:
  using Apply = std::function<void()>;
  using Work = std::function<Apply(Progress&)>;

  explicit TaskRunner(QObject* parent = nullptr);
  ~TaskRunner() override;

  /// Starts `work`; returns false (and does nothing) while another task runs.
  bool run(const QString& title, Work work);
  bool busy() const { return busy_; }
  QString currentTitle() const { return title_; }
  /// Blocks (processing events) until the current task has finished; for tests and quitting.
  void waitForFinished();

public slots:
  void cancel();

signals:
  void started(const QString& title);
  /// fraction in [0, 1]; delivered on the GUI thread.
  void progressChanged(double fraction, const QString& message);
  /// ok = false for failure or cancellation; message says why.
  void finished(bool ok, const QString& title, const QString& message);

private:
  void complete(bool ok, const QString& message, Apply apply);

  bool busy_ = false;
  QString title_;
  std::shared_ptr<Progress> progress_;
};

} // namespace hepatica

#pragma once
// The linked crosshair: one LPS position shared by all slice views. A click
// (or shift-move) in one view sets it; the others jump their slice to it.
#include <QMetaType>
#include <QObject>

#include "scene/ImageGeometry.h"

Q_DECLARE_METATYPE(hepatica::Vec3)

namespace hepatica {

class SliceCursor : public QObject {
  Q_OBJECT
public:
  explicit SliceCursor(QObject* parent = nullptr);

  const Vec3& position() const { return position_; }
  /// False until a position was first set.
  bool isSet() const { return set_; }
  /// `sourceView` names the view that set it ("" for the application), so
  /// that view need not move its own slice.
  void setPosition(const Vec3& lps, const QString& sourceView = {});

signals:
  void changed(const hepatica::Vec3& lps, const QString& sourceView);

private:
  Vec3 position_{0, 0, 0};
  bool set_ = false;
};

} // namespace hepatica

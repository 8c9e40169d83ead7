#include "views/SliceCursor.h"

namespace hepatica {

SliceCursor::SliceCursor(QObject* parent) : QObject(parent) {
  qRegisterMetaType<hepatica::Vec3>("hepatica::Vec3");
}

void SliceCursor::setPosition(const Vec3& lps, const QString& sourceView) {
  if (set_ && lps == position_) return;
  position_ = lps;
  set_ = true;
  emit changed(position_, sourceView);
}

} // namespace hepatica

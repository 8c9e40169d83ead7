#pragma once
// Loads a module's SVG icon from resources; when Qt has no SVG image plugin
// (libqt6svg6 not installed) paints a plain badge with a letter instead so
// the selector never shows blank icons.
#include <QColor>
#include <QIcon>
#include <QImageReader>
#include <QPainter>
#include <QPixmap>

namespace hepatica {

inline QIcon moduleIcon(const QString& resource, QChar letter, const QColor& color) {
  if (QImageReader::supportedImageFormats().contains("svg")) return QIcon(resource);
  QPixmap pix(32, 32);
  pix.fill(Qt::transparent);
  QPainter p(&pix);
  p.setRenderHint(QPainter::Antialiasing);
  p.setBrush(color);
  p.setPen(Qt::NoPen);
  p.drawRoundedRect(2, 2, 28, 28, 6, 6);
  p.setPen(Qt::white);
  QFont f = p.font();
  f.setBold(true);
  f.setPixelSize(18);
  p.setFont(f);
  p.drawText(pix.rect(), Qt::AlignCenter, QString(letter));
  return QIcon(pix);
}

} // namespace hepatica

namespace hepatica {

/// An eye (open: shown, closed: hidden) painted in code, independent of SVG support.
inline QIcon eyeIcon(bool open) {
  QPixmap pix(16, 16);
  pix.fill(Qt::transparent);
  QPainter p(&pix);
  p.setRenderHint(QPainter::Antialiasing);
  QColor ink = open ? QColor(40, 40, 40) : QColor(150, 150, 150);
  p.setPen(QPen(ink, 1.4));
  if (open) {
    p.drawEllipse(QRectF(1.5, 4.0, 13.0, 8.0));
    p.setBrush(ink);
    p.drawEllipse(QRectF(5.5, 5.5, 5.0, 5.0));
  } else {
    p.drawArc(QRectF(1.5, 2.0, 13.0, 8.0), 180 * 16, 180 * 16);
    p.drawLine(QPointF(2.0, 14.0), QPointF(14.0, 2.0));
  }
  return QIcon(pix);
}

} // namespace hepatica

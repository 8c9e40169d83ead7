#include "HistogramWidget.h"

#include <algorithm>

#include <QPainter>

namespace hepatica {

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent) { setMinimumHeight(140); }

void HistogramWidget::setHistogram(const std::vector<double>& edges, const std::vector<int>& counts, const QString& title) {
  edges_ = edges.size() == counts.size() + 1 ? edges : std::vector<double>{};
  counts_ = edges_.empty() ? std::vector<int>{} : counts;
  title_ = title;
  update();
}

void HistogramWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm(font());
  const int left = 8, right = 8, top = fm.height() + 6, bottom = fm.height() + 8;
  const QRect plot(left, top, width() - left - right, height() - top - bottom);
  p.setPen(palette().text().color());
  p.drawText(QRect(0, 2, width(), fm.height()), Qt::AlignHCenter, title_);
  if (counts_.empty() || plot.width() < 10 || plot.height() < 10) {
    p.drawText(plot, Qt::AlignCenter, tr("no map yet"));
    return;
  }
  const int peak = std::max(1, *std::max_element(counts_.begin(), counts_.end()));
  const double lo = edges_.front(), hi = edges_.back();
  auto x = [&](double v) { return plot.left() + (v - lo) / (hi - lo) * plot.width(); };
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(70, 110, 180));
  for (size_t i = 0; i < counts_.size(); ++i) {
    const double h = double(counts_[i]) / peak * plot.height();
    p.drawRect(QRectF(x(edges_[i]), plot.bottom() - h, std::max(1.0, x(edges_[i + 1]) - x(edges_[i]) - 1), h));
  }
  p.setPen(palette().text().color());
  p.drawLine(plot.bottomLeft(), plot.bottomRight());
  if (lo < 0 && hi > 0) p.drawLine(QPointF(x(0), plot.top()), QPointF(x(0), plot.bottom()));
  const int y = plot.bottom() + 4;
  p.drawText(QRect(plot.left(), y, plot.width(), fm.height()), Qt::AlignLeft, QString::number(lo) + "°");
  p.drawText(QRect(plot.left(), y, plot.width(), fm.height()), Qt::AlignHCenter, tr("angle difference"));
  p.drawText(QRect(plot.left(), y, plot.width(), fm.height()), Qt::AlignRight, QString::number(hi) + "°");
}

} // namespace hepatica

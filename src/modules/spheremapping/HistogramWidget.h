#pragma once
// A bar plot of a histogram (the angle-distortion histogram of a map, the
// paper's Figure 7d) drawn with QPainter.
#include <vector>

#include <QString>
#include <QWidget>

namespace hepatica {

class HistogramWidget : public QWidget {
public:
  explicit HistogramWidget(QWidget* parent = nullptr);
  /// `edges` has counts.size() + 1 entries; an empty histogram clears the plot.
  void setHistogram(const std::vector<double>& edges, const std::vector<int>& counts, const QString& title);
  const std::vector<int>& counts() const { return counts_; }
  QSize sizeHint() const override { return {320, 180}; }

protected:
  void paintEvent(QPaintEvent*) override;

private:
  std::vector<double> edges_;
  std::vector<int> counts_;
  QString title_;
};

} // namespace hepatica

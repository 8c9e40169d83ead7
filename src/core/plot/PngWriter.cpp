#include "plot/PngWriter.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/TextFile.h"
#include "plot/FigureLayout.h"

namespace hepatica::plot {

std::string asciiForRaster(const std::string& text) {
  static const std::pair<const char*, const char*> replacements[] = {
      {"\u00b0", "deg"}, {"\u00b1", "+/-"}, {"\u00b5", "u"}, {"\u03bc", "u"}, {"\u00b2", "^2"},
      {"\u2013", "-"},    {"\u2014", "-"},   {"\u2212", "-"}, {"\u00d7", "x"}, {"\u2264", "<="}, {"\u2265", ">="}};
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = text[i];
    if (c < 0x80) {
      out += char(c);
      ++i;
      continue;
    }
    bool replaced = false;
    for (const auto& [from, to] : replacements) {
      const size_t len = std::char_traits<char>::length(from);
      if (text.compare(i, len, from) == 0) {
        if (std::string(to) == "deg" && !out.empty() && std::isdigit(static_cast<unsigned char>(out.back())))
          out += ' '; // "30°" reads "30 deg", "[°]" reads "[deg]"
        out += to;
        i += len;
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    out += '?';
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;
  }
  return out;
}

namespace {

constexpr int kShift = 4; // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

cv::Scalar bgr(const Color& c) { return cv::Scalar(c.b, c.g, c.r); }

class Rasterizer {
public:
  Rasterizer(const Drawing& d, double scale)
      : scale_(scale), image_(int(std::lround(d.height * scale)), int(std::lround(d.width * scale)), CV_8UC3,
                              bgr(d.background)) {}

  void draw(const Shape& s) {
    switch (s.kind) {
    case Shape::Kind::Line:
    case Shape::Kind::Polyline: polyline(s); break;
    case Shape::Kind::Rect: rect(s); break;
    case Shape::Kind::Circle: circle(s); break;
    case Shape::Kind::Text: text(s); break;
    }
  }

  const cv::Mat& image() const { return image_; }

private:
  cv::Point fixed(const Point& p) const {
    return {int(std::lround(p.x * scale_ * kOne)), int(std::lround(p.y * scale_ * kOne))};
  }
  int thickness(double w) const { return std::max(1, int(std::lround(w * scale_))); }

  void polyline(const Shape& s) {
    if (!s.stroke || s.points.size() < 2) return;
    std::vector<cv::Point> pts;
    for (const Point& p : s.points) pts.push_back(fixed(p));
    cv::polylines(image_, std::vector<std::vector<cv::Point>>{pts}, false, bgr(*s.stroke), thickness(s.strokeWidth),
                  cv::LINE_AA, kShift);
  }

  void rect(const Shape& s) {
    const Point a = s.points[0], b = s.points[1];
    const std::vector<cv::Point> corners{fixed(a), fixed({b.x, a.y}), fixed(b), fixed({a.x, b.y})};
    if (s.fill) cv::fillConvexPoly(image_, corners, bgr(*s.fill), cv::LINE_AA, kShift);
    if (s.stroke)
      cv::polylines(image_, std::vector<std::vector<cv::Point>>{corners}, true, bgr(*s.stroke),
                    thickness(s.strokeWidth), cv::LINE_AA, kShift);
  }

  void circle(const Shape& s) {
    const cv::Point c = fixed(s.points[0]);
    const int r = int(std::lround(s.radius * scale_ * kOne));
    if (s.fill) cv::circle(image_, c, r, bgr(*s.fill), cv::FILLED, cv::LINE_AA, kShift);
    if (s.stroke) cv::circle(image_, c, r, bgr(*s.stroke), thickness(s.strokeWidth), cv::LINE_AA, kShift);
  }

  /// Hershey simplex, scaled so that capitals are 0.72 em high like a sans-serif.
  void text(const Shape& s) {
    const std::string t = asciiForRaster(s.text);
    if (t.empty()) return;
    const int face = cv::FONT_HERSHEY_SIMPLEX;
    const int baseCap = cv::getTextSize("H", face, 1.0, 1, nullptr).height;
    const double fontScale = 0.72 * s.fontSize * scale_ / baseCap;
    const int weight = std::max(1, int(std::lround(fontScale * (s.bold ? 2.4 : 1.4))));
    int baseline = 0;
    const cv::Size size = cv::getTextSize(t, face, fontScale, weight, &baseline);
    const double shift = s.anchor == Anchor::Start ? 0 : s.anchor == Anchor::Middle ? size.width / 2.0 : size.width;
    const cv::Scalar ink = bgr(s.stroke.value_or(Color{0, 0, 0}));
    const double x = s.points[0].x * scale_, y = s.points[0].y * scale_;
    if (!s.vertical) {
      cv::putText(image_, t, cv::Point(int(std::lround(x - shift)), int(std::lround(y))), face, fontScale, ink, weight,
                  cv::LINE_AA);
      return;
    }
    // Vertical text: draw horizontally on white, turn it, keep the darker pixels.
    cv::Mat strip(size.height + baseline + 2 * weight, size.width + 2 * weight, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, t, cv::Point(weight, size.height + weight), face, fontScale, ink, weight, cv::LINE_AA);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    // The anchor is on the baseline; for rotate(-90) the baseline runs upwards through x.
    const int left = int(std::lround(x - size.height - weight));
    const int top = int(std::lround(y - (turned.rows - shift) + weight));
    const cv::Rect target(left, top, turned.cols, turned.rows);
    const cv::Rect clipped = target & cv::Rect(0, 0, image_.cols, image_.rows);
    if (clipped.empty()) return;
    cv::Mat dst = image_(clipped);
    cv::min(dst, turned(cv::Rect(clipped.x - left, clipped.y - top, clipped.width, clipped.height)), dst);
  }

  double scale_;
  cv::Mat image_;
};

} // namespace

std::vector<std::uint8_t> encodePng(const Figure& figure, const PngOptions& options) {
  if (!(options.scale > 0 && options.scale <= 8)) throw std::invalid_argument("PNG scale must be in (0, 8]");
  const Drawing d = layoutFigure(figure);
  Rasterizer r(d, options.scale);
  for (const Shape& s : d.shapes) r.draw(s);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", r.image(), bytes)) throw std::runtime_error("PNG encoding failed");
  return bytes;
}

void writePng(const Figure& figure, const std::string& path, const PngOptions& options) {
  const std::vector<std::uint8_t> bytes = encodePng(figure, options);
  io::writeBinaryFile(path, bytes.data(), bytes.size());
}

} // namespace hepatica::plot

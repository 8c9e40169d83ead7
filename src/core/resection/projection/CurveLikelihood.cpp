#include "resection/projection/CurveLikelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/IOCommon.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

namespace {

using nlohmann::json;

/// Position channels: the coordinates in the liver's standardised LPS frame
/// and their squares, so that a linear model can express a band ("near the
/// middle from left to right") and not only a half-space.
void appendPositions(const TriMesh& mesh, ShapeFeatures& f) {
  const Eigen::Index n = mesh.V.rows(), c0 = f.values.cols();
  f.values.conservativeResize(n, c0 + 6);
  const char* axes[3] = {"L", "P", "S"};
  for (int a = 0; a < 3; ++a) {
    Eigen::VectorXd x = mesh.V.col(a);
    x.array() -= x.mean();
    const double sd = std::sqrt(x.squaredNorm() / double(std::max<Eigen::Index>(1, n)));
    if (sd > 0) x /= sd;
    f.values.col(c0 + a) = x;
    f.values.col(c0 + 3 + a) = x.array().square().matrix();
    f.names.push_back(std::string("position:") + axes[a]);
  }
  for (int a = 0; a < 3; ++a) f.names.push_back(std::string("position:") + axes[a] + "^2");
}

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

} // namespace

ShapeFeatures curveFeatures(const TriMesh& mesh) {
  ShapeFeatures f = shapeFeatures(mesh, ShapeFeatureOptions{});
  appendPositions(mesh, f);
  return f;
}

std::vector<int> curveLabels(const TriMesh& mesh, const std::vector<Vec3>& curve, const CurveTrainingOptions& o) {
  if (curve.empty()) throw std::invalid_argument("curve labels: the curve has no points");
  std::vector<int> label(size_t(mesh.vertexCount()), -1);
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const double d = pointToPolyline(vertexPosition(mesh, v), curve);
    if (d <= o.positiveRadius) label[size_t(v)] = 1;
    else if (d <= o.corridorRadius) label[size_t(v)] = 0;
  }
  return label;
}

Eigen::VectorXd CurveLikelihoodModel::probability(const ShapeFeatures& features) const {
  if (features.names != channels)
    throw std::invalid_argument("curve likelihood '" + curve + "': the surface's feature channels differ from the model's");
  Eigen::VectorXd z = features.values * weights;
  z.array() += bias;
  return z.unaryExpr([](double v) { return sigmoid(v); });
}

CurveLikelihoodModel trainCurveLikelihood(const std::string& curve, const std::vector<AnnotatedCurve>& livers,
                                          const std::vector<std::string>& exclude, const CurveTrainingOptions& o) {
  CurveLikelihoodModel m;
  m.curve = curve, m.training = o;
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> y, w;
  for (const AnnotatedCurve& l : livers) {
    if (std::find(exclude.begin(), exclude.end(), l.name) != exclude.end()) continue;
    if (!l.mesh) throw std::invalid_argument("curve likelihood: liver '" + l.name + "' has no surface");
    const auto features = l.features ? l.features : std::make_shared<const ShapeFeatures>(curveFeatures(*l.mesh));
    if (m.channels.empty()) m.channels = features->names;
    if (features->names != m.channels)
      throw std::invalid_argument("curve likelihood: liver '" + l.name + "' has other feature channels than the first");
    const std::vector<int> label = curveLabels(*l.mesh, l.curve, o);
    const auto pos = std::count(label.begin(), label.end(), 1), neg = std::count(label.begin(), label.end(), 0);
    if (pos == 0 || neg == 0)
      throw std::invalid_argument("curve likelihood: liver '" + l.name + "': no vertex within " +
                                  std::to_string(o.positiveRadius) + " mm of its " + curve + (pos ? " corridor" : ""));
    for (size_t v = 0; v < label.size(); ++v) {
      if (label[v] < 0) continue;
      rows.push_back(features->values.row(Eigen::Index(v)));
      y.push_back(label[v]);
      w.push_back(0.5 / double(label[v] ? pos : neg)); // each liver weighs 1, its classes 1/2 each
    }
    m.trainedOn.push_back(l.name);
  }
  if (m.trainedOn.empty()) throw std::invalid_argument("curve likelihood: no annotated liver left after the leave-out");
  const Eigen::Index n = Eigen::Index(rows.size()), k = Eigen::Index(m.channels.size()) + 1;
  Eigen::MatrixXd X(n, k);
  for (Eigen::Index i = 0; i < n; ++i) X.row(i) << rows[size_t(i)], 1.0;
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), n), W(w.data(), n);
  const double lambda = o.ridge * W.sum();
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(k);
  for (int it = 0; it < o.iterations; ++it) { // Newton on the weighted, ridge-penalised log-likelihood
    const Eigen::VectorXd p = (X * beta).unaryExpr([](double v) { return sigmoid(v); });
    Eigen::VectorXd grad = X.transpose() * (W.array() * (p - Y).array()).matrix();
    grad.head(k - 1) += lambda * beta.head(k - 1);
    const Eigen::VectorXd h = W.array() * p.array() * (1.0 - p.array());
    Eigen::MatrixXd H = X.transpose() * h.asDiagonal() * X;
    H.diagonal().head(k - 1).array() += lambda;
    H.diagonal().array() += 1e-12;
    const Eigen::VectorXd step = H.ldlt().solve(grad);
    beta -= step;
    if (step.norm() < 1e-9 * (1.0 + beta.norm())) break;
  }
  m.weights = beta.head(k - 1);
  m.bias = beta[k - 1];
  return m;
}

double rocAuc(const Eigen::VectorXd& score, const std::vector<int>& labels) {
  std::vector<std::pair<double, int>> s;
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 0 || labels[i] == 1) s.push_back({score[Eigen::Index(i)], labels[i]});
  std::sort(s.begin(), s.end());
  double pos = 0, neg = 0, rankSum = 0;
  for (size_t i = 0; i < s.size();) {
    size_t j = i;
    while (j < s.size() && s[j].first == s[i].first) ++j;
    const double rank = 0.5 * double(i + j + 1); // mean 1-based rank of the tie group
    for (size_t t = i; t < j; ++t)
      if (s[t].second) rankSum += rank, ++pos;
      else ++neg;
    i = j;
  }
  if (pos == 0 || neg == 0) return std::numeric_limits<double>::quiet_NaN();
  return (rankSum - pos * (pos + 1) / 2) / (pos * neg);
}

std::string curveModelsToJson(const std::vector<CurveLikelihoodModel>& models) {
  json out = {{"format", "hepatica-curve-likelihood"}, {"version", 1}, {"models", json::array()}};
  for (const CurveLikelihoodModel& m : models) {
    json w = json::object();
    for (size_t c = 0; c < m.channels.size(); ++c) w[m.channels[c]] = m.weights[Eigen::Index(c)];
    out["models"].push_back({{"curve", m.curve},
                             {"channels", m.channels},
                             {"weights", std::vector<double>(m.weights.data(), m.weights.data() + m.weights.size())},
                             {"bias", m.bias},
                             {"weight_by_channel", w},
                             {"positive_radius_mm", m.training.positiveRadius},
                             {"corridor_radius_mm", m.training.corridorRadius},
                             {"ridge", m.training.ridge},
                             {"trained_on", m.trainedOn}});
  }
  return out.dump(2) + "\n";
}

std::vector<CurveLikelihoodModel> curveModelsFromJson(const std::string& text, const std::string& what) {
  std::vector<CurveLikelihoodModel> out;
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != "hepatica-curve-likelihood")
      throw io::IOError(what, "not a curve-likelihood model (format is not \"hepatica-curve-likelihood\")");
    for (const json& m : j.at("models")) {
      CurveLikelihoodModel c;
      c.curve = m.at("curve").get<std::string>();
      c.channels = m.at("channels").get<std::vector<std::string>>();
      const auto w = m.at("weights").get<std::vector<double>>();
      if (w.size() != c.channels.size())
        throw io::IOError(what, "model '" + c.curve + "' has " + std::to_string(w.size()) + " weights for " +
                                    std::to_string(c.channels.size()) + " channels");
      c.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), Eigen::Index(w.size()));
      c.bias = m.at("bias").get<double>();
      c.training.positiveRadius = m.value("positive_radius_mm", c.training.positiveRadius);
      c.training.corridorRadius = m.value("corridor_radius_mm", c.training.corridorRadius);
      c.training.ridge = m.value("ridge", c.training.ridge);
      c.trainedOn = m.value("trained_on", std::vector<std::string>{});
      out.push_back(c);
    }
  } catch (const json::exception& e) {
    throw io::IOError(what, std::string("malformed curve-likelihood model: ") + e.what());
  }
  if (out.empty()) throw io::IOError(what, "the file holds no model");
  return out;
}

std::vector<CurveLikelihoodModel> readCurveModels(const std::string& path) {
  io::detail::requireReadableFile(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw io::IOError(path, "cannot read");
  return curveModelsFromJson(text.str(), path);
}

} // namespace hepatica

#pragma once
// How likely each vertex of a liver surface is to lie on an anatomical curve
// (the falciform ligament, the inferior ridge), from features that need no
// annotation of that liver: hull depth and concavity at three radii and three
// smoothing levels (mapping/FeatureSphericalRegistration.h shapeFeatures) and
// the vertex position in the liver's own standardised frame (the livers come
// in the scanner's LPS frame, so "left of the centroid" means the same on each).
//
// The model is a logistic regression over those channels, trained on livers
// whose curve is marked (positives: vertices within `positiveRadius` of the
// curve; negatives: the others within `corridorRadius`, the region where a
// projected curve can land), each liver weighted equally and the two classes
// balanced per liver. It is small enough to read: one weight per channel.
// Or (`boostedRounds` > 0) gradient-boosted small trees over the same channels
// (logistic loss, Newton leaf values, thresholds at per-channel quantiles):
// a band or a step in one channel and, at depth 2, one channel's effect
// depending on another's; still readable as thresholds and a gain per channel.
// Saved and read as JSON (`hepatica-cli learn-landmarks --curve-model`,
// `hepatica-cli project --refine-curves`; docs/resection.md).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mapping/FeatureSphericalRegistration.h"
#include "mapping/TriMesh.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

/// The model's input channels on one liver, each standardised over its vertices.
ShapeFeatures curveFeatures(const TriMesh& mesh);

/// `features` with channels relative to an anchor on the liver (e.g. its umbilical notch, where the ligament
/// ends): the offset from the anchor along L, P and S over the liver's spread along that axis (as the position
/// channels), their squares, and the distance over the mean spread; names "anchor:L" ... "anchor:distance".
ShapeFeatures withAnchorChannels(const ShapeFeatures& features, const TriMesh& mesh, const Vec3& anchor);

/// One annotated liver for training: its surface, its features
/// (curveFeatures; computed when null) and the marked curve on it (LPS mm).
struct AnnotatedCurve {
  std::string name;
  const TriMesh* mesh = nullptr;
  std::shared_ptr<const ShapeFeatures> features;
  std::vector<Vec3> curve;
};

struct CurveTrainingOptions {
  double positiveRadius = 3.0;  ///< mm: about half the edge length of a 6,000-vertex liver
  double corridorRadius = 30.0; ///< mm: negatives from this band (where projections land)
  double ridge = 1e-3;          ///< L2 weight per sample weight (keeps collinear channels finite)
  int iterations = 30;          ///< Newton steps at most
  int boostedRounds = 0;        ///< 0: logistic regression; > 0: that many boosted trees instead
  int treeDepth = 1;            ///< of each boosted tree (1: stumps)
  double learningRate = 0.1;    ///< shrinkage of each tree's leaf values
  int bins = 32;                ///< candidate thresholds per channel (quantiles of the training samples)
};

/// One node of a boosted tree: a split (channel >= 0: value <= threshold goes to `left`) or a leaf (`value`).
struct CurveTreeNode {
  int channel = -1;
  double threshold = 0;
  int left = -1, right = -1;
  double value = 0;
};

struct CurveLikelihoodModel {
  std::string curve;                 ///< e.g. "ligament"; a model file may hold one per curve
  std::vector<std::string> channels; ///< curveFeatures names, in order
  Eigen::VectorXd weights;           ///< one per channel (logistic model)
  double bias = 0;
  std::vector<std::vector<CurveTreeNode>> trees; ///< boosted model (root first); empty for the logistic one
  std::vector<double> gainByChannel;             ///< boosted model: summed split gain per channel (what it uses)
  bool boosted() const { return !trees.empty(); }
  CurveTrainingOptions training;
  std::vector<std::string> trainedOn; ///< the livers' names (the leave-out can be checked)

  /// Per vertex in [0, 1]. Throws std::invalid_argument when the channels differ.
  Eigen::VectorXd probability(const ShapeFeatures& features) const;
};

/// Trains on every liver whose name is not in `exclude` (the leave-out: the
/// livers a validation pair projects between never reach their own model).
/// Throws std::invalid_argument when no liver is left, a liver has no curve
/// point near its surface, or the channels differ between livers.
CurveLikelihoodModel trainCurveLikelihood(const std::string& curve, const std::vector<AnnotatedCurve>& livers,
                                          const std::vector<std::string>& exclude = {},
                                          const CurveTrainingOptions& options = {});

/// Labels for the training and the measurement: 1 within positiveRadius of
/// the curve, 0 within the corridor, -1 outside (unused).
std::vector<int> curveLabels(const TriMesh& mesh, const std::vector<Vec3>& curve, const CurveTrainingOptions& options);

/// Area under the ROC curve of `score` for the labels (1 / 0; others ignored),
/// ties counted half. NaN when one class is empty.
double rocAuc(const Eigen::VectorXd& score, const std::vector<int>& labels);

/// JSON: {"format": "hepatica-curve-likelihood", "version": 1, "models": [...]}.
std::string curveModelsToJson(const std::vector<CurveLikelihoodModel>& models);
/// Throws io::IOError "<what>: <reason>" for a malformed file.
std::vector<CurveLikelihoodModel> curveModelsFromJson(const std::string& text, const std::string& what);
/// The models of a file (curveModelsToJson); io::IOError naming it when missing or malformed.
std::vector<CurveLikelihoodModel> readCurveModels(const std::string& path);

} // namespace hepatica

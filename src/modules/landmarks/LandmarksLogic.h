#pragma once
// Logic of the Landmarks module (Qt-free): template landmarks on a model
// surface kept in a MarkupsNode (landmarks/SurfaceLandmarks.h) that refers
// to its model (role::LandmarksOf). Every point is snapped to the model's
// surface and bound to its triangle. Each edit is one undo step; refused
// edits (locked node or point, no model) change nothing.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "landmarks/PathLandmarks.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

class MarkupsNode;
class ModelNode;
class Scene;

class LandmarksLogic {
public:
  explicit LandmarksLogic(Scene* scene);
  ~LandmarksLogic();
  Scene* scene() const { return scene_; }

  /// Built-in templates followed by the ones loaded or added by the user.
  std::vector<LandmarkTemplate> templates() const;
  const LandmarkTemplate* findTemplate(const std::string& id) const;
  /// Adds (or replaces, by id) a user template; throws io::IOError.
  const LandmarkTemplate& loadTemplate(const std::string& path);
  void addTemplate(const LandmarkTemplate& t);

  /// A point list "<model> landmarks" with one unplaced point per template
  /// landmark, referring to `model`; undoable. Null without a model.
  MarkupsNode* createLandmarks(ModelNode* model, const LandmarkTemplate& t);
  ModelNode* modelOf(const MarkupsNode* landmarks) const;
  /// Landmark nodes of a model.
  std::vector<MarkupsNode*> landmarksOf(const ModelNode* model) const;
  const LandmarkTemplate* templateOf(const MarkupsNode* landmarks) const;

  /// Places the next unplaced (or proposed) landmark at the surface point
  /// nearest `lps`; returns its index or -1 (nothing left, locked, no model).
  /// `lps` is in world coordinates (where the views show it). Landmarks are
  /// stored in their model's coordinates, under the model's transform, so
  /// they stay on the surface whatever transform the model is under.
  int placeNext(MarkupsNode* node, const Vec3& lps);
  /// Places or moves landmark `index` to the surface point nearest `lps`
  /// (world coordinates, as placeNext).
  bool place(MarkupsNode* node, int index, const Vec3& lps);
  /// For the views' drags (views::addPointMover): re-snaps a dragged
  /// landmark to its model's surface; false for points that are not
  /// template landmarks of a model (the view moves those itself). Joins the
  /// drag's open undo step.
  bool moveDragged(MarkupsNode* node, int index, const Vec3& world);
  /// Proposed -> placed (the user accepts the proposal where it is).
  bool confirm(MarkupsNode* node, int index);
  int confirmAll(MarkupsNode* node);
  bool skip(MarkupsNode* node, int index);
  /// Back to unplaced: position forgotten, binding removed.
  bool unplace(MarkupsNode* node, int index);
  /// Removes the point from the node altogether.
  bool remove(MarkupsNode* node, int index);
  bool rename(MarkupsNode* node, int index, const std::string& label);

  /// Fills every unplaced, unskipped landmark that has a rule with its
  /// proposal (status Preview); returns how many were filled.
  int propose(MarkupsNode* node, const ProposalOptions& options = {});
  /// The frame the proposal rules read the node's model in: `requested` as
  /// it resolves for that model alone, or, with `pairedWith`, for the pair
  /// of livers it forms with that model (one frame for both, so that their
  /// proposals correspond: choosePairFrame). The choice says why.
  FrameChoice proposalFrame(const MarkupsNode* node, ProposalFrame requested, const ModelNode* pairedWith = nullptr) const;
  /// The resection-path curves of the node's model in the scene: curves
  /// named after a path of the template's fromPath rules (LHV, ... RPV, as
  /// the Resection module and `hepatica-cli resection` name them), those the
  /// Resection module computed for this model first (its "resection.liver"
  /// attribute), else any curve of that name.
  std::vector<MarkupsNode*> pathCurvesFor(const MarkupsNode* node) const;
  /// Places the template's landmarks defined on the resection paths
  /// (PathLandmarks.h) on `curves`, as proposals to accept (placed or
  /// skipped landmarks are kept); one undo step; returns how many. Curves
  /// and model may be under different transforms (each curve is read in the
  /// model's frame); `options.frame` is the proposals' frame.
  int placeOnPaths(MarkupsNode* node, const std::vector<MarkupsNode*>& curves, const PathLandmarkOptions& options = {});
  /// Proposal vs placed distances for the node's placed landmarks.
  std::vector<ProposalDistance> proposalDistances(const MarkupsNode* node, const ProposalOptions& options = {}) const;

  /// The surface locator of a model (cached until its polydata changes).
  const SurfaceLocator* surfaceOf(const ModelNode* model) const;

  static void save(MarkupsNode* node, const std::string& path);
  /// Reads a .mrk.json/.csv as landmarks of `model` (first markup in the
  /// file); points are snapped to the model with bindings recomputed where
  /// missing or stale. Undoable. Throws io::IOError.
  MarkupsNode* load(const std::string& path, ModelNode* model);

private:
  bool editable(const MarkupsNode* node, int index) const;

  Scene* scene_;
  std::vector<LandmarkTemplate> userTemplates_;
  struct CachedLocator {
    unsigned long mtime = 0;
    std::unique_ptr<SurfaceLocator> locator;
  };
  mutable std::map<std::string, CachedLocator> locators_;
};

} // namespace hepatica

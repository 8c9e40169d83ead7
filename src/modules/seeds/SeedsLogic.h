#pragma once
// Logic of the Seeds module (Qt-free): liver seed lists are point-list
// markups nodes marked with the attribute kSeedsAttribute and referencing
// their CT (role::ReferenceVolume, as the demo case's "Seeds" do). Edits go
// through MarkupsLogic, so each is one undo step; a drag is one step too.
// Seeds are stored in their list's own coordinates, as every markup; the
// positions this logic takes are world LPS (where the views show them), so
// a list under a parent transform keeps its seeds where they were clicked.
#include <string>
#include <vector>

#include <vtkWeakPointer.h>

#include "MarkupsLogic.h"
#include "scene/MarkupsNode.h"
#include "segmentation/SeedCheck.h"

namespace hepatica {

class Scene;
class VolumeNode;
struct LiverSegmentationParameters;

class SeedsLogic {
public:
  static constexpr const char* kSeedsAttribute = "LiverSeeds";

  explicit SeedsLogic(Scene* scene) : scene_(scene), markups_(scene) {}
  Scene* scene() const { return scene_; }
  MarkupsLogic& markups() { return markups_; }

  /// A point list with the attribute set, or one referencing a volume
  /// (ReferenceVolume) — the convention of the demo case's seeds.
  static bool isSeedList(const MarkupsNode* node);
  /// The seed lists of `ct` (all seed lists when ct is null), scene order.
  std::vector<MarkupsNode*> seedLists(const VolumeNode* ct = nullptr) const;

  /// A new, empty seed list ("Seeds", made unique) for `ct`, one undo step.
  MarkupsNode* createSeedList(VolumeNode* ct);
  /// Marks an existing point list as the seeds of `ct` (undoable); false
  /// for a node that is not a point list.
  bool adopt(MarkupsNode* node, VolumeNode* ct);

  /// -1 when the list is locked or null. `world`: LPS in world coordinates.
  int addSeed(MarkupsNode* seeds, const Vec3& world);
  bool moveSeed(MarkupsNode* seeds, int index, const Vec3& world);
  int removeSeeds(MarkupsNode* seeds, const std::vector<int>& indices);

  /// A drag: the point follows dragTo() without undo steps; endDrag() makes
  /// the whole drag one "Move point" step (none when it did not move).
  /// beginDrag returns false for a locked list or point or a bad index.
  bool beginDrag(MarkupsNode* seeds, int index);
  void dragTo(const Vec3& world);
  bool endDrag();
  bool dragging() const { return dragNode_ != nullptr; }

  /// Seed `index` in `ct`'s own coordinates (through both nodes' parent
  /// transforms): where the segmentation and the seed checks look.
  static Vec3 positionInVolume(const MarkupsNode& seeds, int index, const VolumeNode& ct);
  /// The segmentation's input check for every defined seed.
  static std::vector<SeedCheck> check(const MarkupsNode& seeds, const VolumeNode& ct,
                                      const LiverSegmentationParameters& params);
  /// The messages of the failed checks, one line each; empty when all pass.
  static std::string problems(const MarkupsNode& seeds, const VolumeNode& ct,
                              const LiverSegmentationParameters& params);

  /// Writes .mrk.json (io::IOError on failure).
  static void save(MarkupsNode* seeds, const std::string& path);
  /// Reads every point list of a .mrk.json/.csv file into the scene as seed
  /// lists of `ct`, in one undo step; throws io::IOError (scene unchanged).
  std::vector<MarkupsNode*> load(const std::string& path, VolumeNode* ct);

private:
  void mark(MarkupsNode* node, VolumeNode* ct);

  Scene* scene_;
  MarkupsLogic markups_;
  vtkWeakPointer<MarkupsNode> dragNode_;
  int dragIndex_ = -1;
  Vec3 dragStart_{0, 0, 0};
};

} // namespace hepatica

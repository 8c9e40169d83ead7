#pragma once
// Saving and loading a whole scene (like Slicer's .mrb): a folder, or a zip
// when the path ends in .zip or .hepatica, holding scene.json (format
// version, layout, every node's properties in scene order) and one data file
// per data node: Volume .nrrd, Segmentation .seg.nrrd, Model .vtp,
// Markups .mrk.json. Display and transform nodes live in scene.json only.
#include <string>

#include "io/IOCommon.h"
#include "util/Progress.h"

namespace hepatica {
class Scene;
}

namespace hepatica::io {

inline constexpr int kSceneFormatVersion = 1;

/// Atomic: the bundle is written under a temporary name and renamed over
/// `path`. An existing folder is only replaced when it is a scene bundle.
void saveScene(const Scene& scene, const std::string& path, Progress& progress = noProgress());

/// Loads into a temporary scene first; only after complete success is
/// `scene` cleared and given the loaded nodes (same IDs) and layout, inside
/// one batch. On any error `scene` is left unchanged.
void loadScene(Scene& scene, const std::string& path, Progress& progress = noProgress());

} // namespace hepatica::io

#pragma once
// Landmarks of a template on one surface, kept in an ordinary MarkupsNode
// (point list) so every markups tool, file and view handles them:
// - one control point per template landmark, in template order, label =
//   the template label, description = the landmark's name;
// - status Defined = placed, Preview = proposed (not yet confirmed; the
//   mapping ignores it), Undefined = not placed;
// - node attributes (saved in scene bundles and, by MarkupsIO, in .mrk.json):
//   kTemplateAttribute (template id), kSkippedAttribute (JSON list of skipped
//   labels), kSurfaceAttribute (JSON {point id: {"cell", "bary"}} binding each
//   placed point to a triangle of the model it was placed on).
#include <optional>
#include <string>
#include <vector>

#include "landmarks/LandmarkTemplate.h"
#include "mesh/SurfaceLocator.h"

namespace hepatica {

class MarkupsNode;

inline constexpr const char* kTemplateAttribute = "landmarks.template";
inline constexpr const char* kSkippedAttribute = "landmarks.skipped";
inline constexpr const char* kSurfaceAttribute = "landmarks.surface";

enum class LandmarkState { Unplaced, Proposed, Placed, Skipped };
std::string toString(LandmarkState s);

/// Adds an Undefined control point for every template landmark the node has
/// no point for (by label), and records the template id. Existing points keep
/// their position and state. Returns how many points were added.
int applyTemplate(MarkupsNode& node, const LandmarkTemplate& t);

LandmarkState landmarkState(const MarkupsNode& node, int index);
/// First point (template order) neither placed nor skipped; -1 when none.
int nextUnplaced(const MarkupsNode& node);

bool isSkipped(const MarkupsNode& node, const std::string& label);
void setSkipped(MarkupsNode& node, const std::string& label, bool skipped);

/// The stored binding of point `index`, when it has one.
std::optional<SurfacePoint> surfaceBinding(const MarkupsNode& node, int index);
void setSurfaceBinding(MarkupsNode& node, int index, const SurfacePoint& s);
void clearSurfaceBinding(MarkupsNode& node, int index);
/// Drops bindings of points that no longer exist (after deletions).
void pruneSurfaceBindings(MarkupsNode& node);

/// Moves point `index` to the surface point nearest `lps`, binds it there and
/// sets its status (Defined or Preview). Returns the snapped point.
SurfacePoint placeOnSurface(MarkupsNode& node, int index, const SurfaceLocator& surface, const Vec3& lps,
                            bool proposed = false);

/// Largest distance between a bound point and the position its binding gives
/// on `surface` (0 when nothing is bound); a check that positions and
/// bindings agree after loading or editing.
double bindingResidual(const MarkupsNode& node, vtkPolyData* surface);

} // namespace hepatica

#pragma once
// Names of the views that display nodes are shown in
// (DisplayNode::viewNames(); the slice views are "axial", "sagittal",
// "coronal"). One definition for the app's views and the modules that
// choose what each 3D view shows.

namespace hepatica::viewname {

inline constexpr const char* ThreeD = "3d";        ///< the main 3D view
inline constexpr const char* SecondThreeD = "3d2"; ///< the second 3D view of the dual layouts (own camera)

} // namespace hepatica::viewname

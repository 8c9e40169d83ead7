#pragma once
// A surface vertex as an Eigen point, for the proposal rules' geometry.
#include <Eigen/Dense>
#include <vtkPolyData.h>

namespace hepatica {

inline Eigen::Vector3d pointOf(vtkPolyData* s, vtkIdType i) {
  double p[3];
  s->GetPoint(i, p);
  return {p[0], p[1], p[2]};
}

} // namespace hepatica

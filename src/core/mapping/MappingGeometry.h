#pragma once
// Discrete differential geometry shared by the maps: cotangent and
// Beltrami element matrices, Beltrami coefficients, stereographic
// projections, face/vertex averaging and orientation tests on the sphere.
// Planar coordinates are complex numbers z = x + iy.
#include <complex>

#include <Eigen/Dense>

#include "mapping/ConstrainedSystem.h"
#include "mapping/TriMesh.h"

namespace hepatica {

using Complex = std::complex<double>;

/// P1 stiffness (cotangent Laplacian, positive semi-definite) element of
/// every face of a 3D mesh: entry (i,j) = e_i . e_j / (4 area), e_i the edge
/// opposite corner i. Degenerate faces get a tiny area floor, not infinity.
ElementMatrices cotangentElements(const Matrix3Xr& V, const Faces& F);
/// The same for a planar mesh.
ElementMatrices cotangentElements(const Eigen::VectorXcd& z, const Faces& F);

/// Elements of the linear Beltrami system on a planar domain: the operator
/// div(A grad u) whose solutions u + iv have Beltrami coefficient mu (per face,
/// |mu| < 1; larger values are clipped to `muBound`).
ElementMatrices beltramiElements(const Eigen::VectorXcd& domain, const Faces& F, const Eigen::VectorXcd& mu,
                                 double muBound = 0.999);

/// Beltrami coefficient per face of the map domain (plane) -> surface (3D),
/// from the pulled-back metric; |mu| < 1 whatever the orientation.
Eigen::VectorXcd beltramiCoefficient(const Eigen::VectorXcd& domain, const Faces& F, const Matrix3Xr& surface);
/// Beltrami coefficient f_zbar / f_z per face of a planar map; |mu| > 1 where
/// the map reverses a triangle's orientation.
Eigen::VectorXcd beltramiCoefficient(const Eigen::VectorXcd& domain, const Faces& F, const Eigen::VectorXcd& map);

/// Projection from the north pole (north -> infinity, south -> 0) and back.
Eigen::VectorXcd projectFromNorth(const Matrix3Xr& S);
Matrix3Xr sphereFromNorthPlane(const Eigen::VectorXcd& z);
/// Projection from the south pole (south -> infinity, north -> 0) and back.
Eigen::VectorXcd projectFromSouth(const Matrix3Xr& S);
Matrix3Xr sphereFromSouthPlane(const Eigen::VectorXcd& z);

/// Vertex values as the mean of the incident faces' values and back.
Eigen::VectorXcd faceToVertex(const Faces& F, int vertexCount, const Eigen::VectorXcd& faceValues);
Eigen::VectorXcd vertexToFace(const Faces& F, const Eigen::VectorXcd& vertexValues);

/// Orientation of each face on the sphere: sign of det(a, b, c) (> 0 means
/// counter-clockwise seen from outside).
Eigen::VectorXd sphereOrientation(const Matrix3Xr& S, const Faces& F);
/// Faces whose orientation on the sphere differs from `sign` (+1 or -1, the
/// orientation of the surface: sign of its signed volume).
int countFlipped(const Matrix3Xr& S, const Faces& F, double sign);
/// +1 when the surface's faces are oriented outward (positive volume), else -1.
double surfaceOrientationSign(const Matrix3Xr& V, const Faces& F);

/// Rows normalised to unit length.
void normalizeRows(Matrix3Xr& S);

} // namespace hepatica

#pragma once
// The sparse symmetric positive definite systems behind every map here
// (cotangent Laplacian, linear Beltrami solver, landmark-constrained
// harmonic map, Beltrami-coefficient smoothing): assembled from one 3x3
// element matrix per triangle, with the constrained (Dirichlet) vertices
// eliminated so that the remaining matrix is SPD and a Cholesky
// factorisation applies. Sparsity pattern, slot table and fill-reducing
// ordering are computed once per constraint set; factorize() is called
// again for each new set of element values and solve() for each
// right-hand side.
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "mapping/TriMesh.h"

namespace hepatica {

enum class SparseBackend {
  Auto,              // CHOLMOD: simplicial below 30k unknowns, supernodal above
  CholmodSupernodal, // CHOLMOD supernodal LL^T (BLAS-3 kernels)
  CholmodSimplicial, // CHOLMOD simplicial LDL^T
  EigenLDLT          // Eigen::SimplicialLDLT (no CHOLMOD), the fallback
};
const char* toString(SparseBackend backend);

/// Per triangle the lower half of its symmetric 3x3 element matrix in the
/// order (0,0), (1,1), (2,2), (1,0), (2,1), (2,0) of the face's corners.
using ElementMatrices = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

class ConstrainedSystem {
public:
  /// `constrained`: vertices whose values are given at solve time (need not
  /// be sorted; duplicates are ignored). Vertices in no face of `faces` must
  /// be constrained, or the matrix is singular.
  /// `manyFactorizations`: the system will be refactorised often (FLASH
  /// iterations), which pays for a nested-dissection (METIS) ordering on
  /// large systems: a third fewer flops per factorisation, a slower analysis.
  ConstrainedSystem(int vertexCount, const Faces& faces, std::vector<int> constrained,
                    SparseBackend backend = SparseBackend::Auto, bool manyFactorizations = false);
  ~ConstrainedSystem();
  ConstrainedSystem(const ConstrainedSystem&) = delete;
  ConstrainedSystem& operator=(const ConstrainedSystem&) = delete;

  /// Numeric factorisation of the free-free block of sum(elements) +
  /// diag(diagonal) (diagonal: per vertex, or empty). False when the matrix
  /// is not positive definite (degenerate triangles, too few constraints).
  bool factorize(const ElementMatrices& elements, const Eigen::VectorXd& diagonal = Eigen::VectorXd());

  /// Solution for every vertex (n x k): constrained rows are
  /// `constrainedValues` (rows in the order of constrained()), free rows solve
  /// A_ff x_f = rhs_f - A_fc x_c. `rhs` is n x k or empty (zero).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& constrainedValues, const Eigen::MatrixXd& rhs = Eigen::MatrixXd()) const;

  const std::vector<int>& constrained() const;
  int freeCount() const;
  SparseBackend backend() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace hepatica

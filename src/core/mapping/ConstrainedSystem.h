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
  Auto,              // CHOLMOD: simplicial below 2k unknowns (30k with manyFactorizations), supernodal above
  CholmodSupernodal, // CHOLMOD supernodal LL^T (BLAS-3 kernels)
  CholmodSimplicial, // CHOLMOD simplicial LDL^T
  EigenLDLT,         // Eigen::SimplicialLDLT (no CHOLMOD), the fallback
  CholmodTwoThreads  // TwoWayCholesky: two halves on two threads and a dense separator; Auto below 20k
                     // unknowns or where no balanced separator is found
};
const char* toString(SparseBackend backend);

/// Per triangle the lower half of its symmetric 3x3 element matrix in the
/// order (0,0), (1,1), (2,2), (1,0), (2,1), (2,0) of the face's corners.
using ElementMatrices = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

/// For systems refactorised many times with similar values (the FLASH
/// loop): factorize() after the first one only assembles the new matrix, and
/// solve() runs conjugate gradients preconditioned by the last numeric
/// factor until the relative residual of every column is below `tolerance`
/// (a fresh factorisation and a direct solve when it is not reached within
/// `maxIterations`, or the iteration breaks down). A solve that needed more
/// than `refactorAfter` iterations makes the next factorize() factorise.
struct FactorReuse {
  bool enabled = false;
  double tolerance = 1e-12;
  int maxIterations = 40;
  int refactorAfter = 12;
};

/// What the solves of one system cost (for the benchmark and tests).
struct SolveStats {
  int factorizations = 0;  // numeric factorisations
  int directSolves = 0;    // solves with a factor of the current matrix
  int iterativeSolves = 0; // solves by preconditioned conjugate gradients
  int iterations = 0;      // their iterations in all
  double maxRelativeResidual = 0.0; // of the iterative solves
  double factorSeconds = 0.0;        // CPU time of the calling thread: analysis and factorisations
  double solveSeconds = 0.0;         // and solves (direct and iterative)
};

/// CPU time of the calling thread (seconds), for the stage timings.
double threadCpuSeconds();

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
  /// Every vertex stays in the pattern, the constrained ones as identity rows
  /// (their couplings moved to the right-hand side), so that setConstrained()
  /// can change the Dirichlet set without a new pattern, ordering, symbolic
  /// analysis or factor memory: for several solves on one mesh with
  /// different constrained sets (the conformal map's harmonic solve and pole
  /// fix). Costs the flops of the whole mesh's factorisation each time.
  struct KeepAllVertices {};
  ConstrainedSystem(int vertexCount, const Faces& faces, std::vector<int> constrained, KeepAllVertices,
                    SparseBackend backend = SparseBackend::Auto);
  ~ConstrainedSystem();
  ConstrainedSystem(const ConstrainedSystem&) = delete;
  ConstrainedSystem& operator=(const ConstrainedSystem&) = delete;

  /// Numeric factorisation of the free-free block of sum(elements) +
  /// diag(diagonal) (diagonal: per vertex, or empty). False when the matrix
  /// is not positive definite (degenerate triangles, too few constraints).
  /// With factor reuse it may only assemble the values and return true; a
  /// matrix that is not positive definite then shows as NaN in solve().
  bool factorize(const ElementMatrices& elements, const Eigen::VectorXd& diagonal = Eigen::VectorXd());

  /// Solution for every vertex (n x k): constrained rows are
  /// `constrainedValues` (rows in the order of constrained()), free rows solve
  /// A_ff x_f = rhs_f - A_fc x_c. `rhs` is n x k or empty (zero). With factor
  /// reuse it may factorise (one caller at a time); its rows are NaN when
  /// the matrix turns out not to be positive definite.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& constrainedValues, const Eigen::MatrixXd& rhs = Eigen::MatrixXd()) const;

  /// A new constrained set for a KeepAllVertices system (std::logic_error
  /// otherwise); factorize() again before solve().
  void setConstrained(std::vector<int> constrained);

  /// Off by default: every factorize() factorises.
  void setFactorReuse(const FactorReuse& reuse);
  const SolveStats& stats() const;

  const std::vector<int>& constrained() const;
  int freeCount() const;
  SparseBackend backend() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace hepatica

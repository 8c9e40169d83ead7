#pragma once
// Sparse SPD Cholesky on two threads by one level of domain decomposition:
// a breadth-first level set of the matrix graph separates the unknowns into
// two halves A and B and a separator S. Each half with the separator,
// [[A_HH, A_HS], [A_SH, A_SS]] (a principal submatrix, so SPD), is ordered
// (AMD inside the half, the separator last) and factorised by CHOLMOD on its
// own thread; the trailing block of its factor is A_SS - A_SH A_HH^-1 A_HS.
// The separator's Schur complement, their sum minus A_SS, is dense and small
// (a ring of ~sqrt(n) unknowns on a mesh) and gets a dense Cholesky
// factorisation. Solves run the two halves' triangular solves on two
// threads as well. Deterministic: each thread's arithmetic is fixed by the
// pattern, not by scheduling. For the systems of ConstrainedSystem
// (docs/mapping.md, "Session 4: conformal map speed").
#include <functional>
#include <memory>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace hepatica {

class TwoWayCholesky {
public:
  using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /// Below this many unknowns analyze() declines (the separator would not
  /// be thin); whether a split pays is the caller's choice (ConstrainedSystem).
  static constexpr int kMinimumUnknowns = 1000;

  TwoWayCholesky();
  ~TwoWayCholesky();
  TwoWayCholesky(const TwoWayCholesky&) = delete;
  TwoWayCholesky& operator=(const TwoWayCholesky&) = delete;

  /// Pattern of the lower triangle of the matrix (CSC, sorted, diagonal
  /// present). False when the graph has no balanced separator (too small,
  /// not connected, or the level set is too large): use one factorisation.
  bool analyze(const SpMat& lower);
  /// Numeric factorisation of `lower` (the analysed pattern). False when the
  /// matrix is not positive definite.
  bool factorize(const SpMat& lower);
  /// A^-1 b for the last factorised matrix (b: n x k).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  /// Sizes of the halves and the separator (for tests and the benchmark).
  int halfSize(int half) const;
  int separatorSize() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs `a` on the calling thread and `b` on a second thread, then joins;
/// rethrows the first exception either raised. Runs them one after the
/// other when the BLAS does not allow concurrent calls.
void inParallel(const std::function<void()>& a, const std::function<void()>& b);

/// False for a single-threaded OpenBLAS build (unlocked work buffers), where
/// two CHOLMOD factorisations on two threads at once corrupt each other.
bool blasAllowsConcurrentCalls();

} // namespace hepatica

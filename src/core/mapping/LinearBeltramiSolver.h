#pragma once
// Linear Beltrami solver (Lui et al.; Choi, Lam & Lui 2015): the planar map
// f with prescribed Beltrami coefficient mu and prescribed positions at
// some vertices, from one sparse SPD solve. The constraint set (and with
// it the sparsity pattern and ordering) is fixed per solver object:
// factorize() once per mu, solve() for as many target sets as needed.
#include <vector>

#include "mapping/ConstrainedSystem.h"
#include "mapping/MappingGeometry.h"

namespace hepatica {

class LinearBeltramiSolver {
public:
  /// `domain`: planar vertex positions; `faces` the triangles the operator is
  /// built on; `constrained` the vertices whose image is prescribed.
  /// `manyFactorizations`: see ConstrainedSystem.
  LinearBeltramiSolver(Eigen::VectorXcd domain, const Faces& faces, std::vector<int> constrained,
                       SparseBackend backend = SparseBackend::Auto, bool manyFactorizations = false);

  /// False when the system is not positive definite (it "degenerates"); with
  /// factor reuse that may show only in solve() (non-finite entries).
  bool factorize(const Eigen::VectorXcd& mu);
  /// Image of every vertex; `targets` in the order of the constructor's
  /// `constrained`. Non-finite entries signal a degenerate solve.
  Eigen::VectorXcd solve(const Eigen::VectorXcd& targets) const;
  /// factorize + solve; returns an empty vector when the solve degenerates.
  Eigen::VectorXcd map(const Eigen::VectorXcd& mu, const Eigen::VectorXcd& targets);

  /// See ConstrainedSystem::setFactorReuse (off by default).
  void setFactorReuse(const FactorReuse& reuse) { system_.setFactorReuse(reuse); }
  const SolveStats& stats() const { return system_.stats(); }

  const std::vector<int>& constrained() const { return constrained_; }
  const Eigen::VectorXcd& domain() const { return domain_; }

private:
  Eigen::VectorXcd domain_;
  Faces faces_;
  std::vector<int> constrained_;
  std::vector<int> sortedRow_; // constrained_[i] -> its row in the system's sorted list
  ConstrainedSystem system_;
};

/// True when every entry is finite.
bool allFinite(const Eigen::VectorXcd& z);

} // namespace hepatica

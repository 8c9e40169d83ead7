#include "mapping/LinearBeltramiSolver.h"

#include <algorithm>
#include <cmath>

namespace hepatica {

LinearBeltramiSolver::LinearBeltramiSolver(Eigen::VectorXcd domain, const Faces& faces, std::vector<int> constrained,
                                           SparseBackend backend, bool manyFactorizations)
    : domain_(std::move(domain)), faces_(faces), constrained_(std::move(constrained)),
      system_(int(domain_.size()), faces_, constrained_, backend, manyFactorizations) {
  const std::vector<int>& sorted = system_.constrained();
  sortedRow_.resize(constrained_.size());
  for (size_t i = 0; i < constrained_.size(); ++i)
    sortedRow_[i] = int(std::lower_bound(sorted.begin(), sorted.end(), constrained_[i]) - sorted.begin());
}

bool LinearBeltramiSolver::factorize(const Eigen::VectorXcd& mu) {
  return system_.factorize(beltramiElements(domain_, faces_, mu));
}

Eigen::VectorXcd LinearBeltramiSolver::solve(const Eigen::VectorXcd& targets) const {
  Eigen::MatrixXd values(Eigen::Index(system_.constrained().size()), 2);
  for (size_t i = 0; i < constrained_.size(); ++i) values.row(sortedRow_[i]) << targets[Eigen::Index(i)].real(), targets[Eigen::Index(i)].imag();
  const Eigen::MatrixXd x = system_.solve(values);
  Eigen::VectorXcd z(x.rows());
  for (Eigen::Index v = 0; v < x.rows(); ++v) z[v] = Complex(x(v, 0), x(v, 1));
  return z;
}

Eigen::VectorXcd LinearBeltramiSolver::map(const Eigen::VectorXcd& mu, const Eigen::VectorXcd& targets) {
  if (!factorize(mu)) return {};
  Eigen::VectorXcd z = solve(targets);
  return allFinite(z) ? z : Eigen::VectorXcd();
}

bool allFinite(const Eigen::VectorXcd& z) {
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!std::isfinite(z[i].real()) || !std::isfinite(z[i].imag())) return false;
  return z.size() > 0;
}

} // namespace hepatica

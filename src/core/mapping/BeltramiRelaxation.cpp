#include "mapping/BeltramiRelaxation.h"

#include <algorithm>
#include <cmath>

#include "mapping/LinearBeltramiSolver.h"

namespace hepatica {

namespace {

double meanAbs(const Eigen::VectorXcd& mu) { return mu.size() > 0 ? mu.cwiseAbs().mean() : 0.0; }

} // namespace

BeltramiRelaxationResult relaxBeltrami(const Eigen::VectorXcd& domain, const Faces& faces, const std::vector<int>& held,
                                       Eigen::VectorXcd map, const std::function<std::vector<int>(const Eigen::VectorXcd&)>& foldedFaces,
                                       const BeltramiRelaxationOptions& o) {
  BeltramiRelaxationResult r;
  const int n = int(domain.size());
  Eigen::VectorXcd targets(Eigen::Index(held.size()));
  for (size_t i = 0; i < held.size(); ++i) targets[Eigen::Index(i)] = map[held[i]];
  LinearBeltramiSolver solver(domain, faces, held, o.backend);
  solver.setFactorReuse(o.factorReuse);
  Eigen::VectorXcd mu = beltramiCoefficient(domain, faces, map);
  double energy = r.meanMuBefore = meanAbs(mu);
  // Each solve moves the coefficient part of the way from the map's own
  // (which the solve reproduces) towards its smoothed, shrunk version; the
  // step halves when the result folds and doubles after a kept step.
  // (Holding the coefficient around the faces a solve folded and trying
  // again did not help: the next solve folds elsewhere; docs/mapping.md.)
  double step = o.firstStep;
  while (r.solves < o.maxSolves && step >= o.minStep) {
    Eigen::VectorXcd clipped = mu; // faces turned over (|mu| > 1, held in place) would swamp their neighbours
    for (Eigen::Index f = 0; f < clipped.size(); ++f)
      if (!(std::abs(clipped[f]) <= o.muBound))
        clipped[f] = std::isfinite(std::abs(clipped[f])) ? clipped[f] * (o.muBound / std::abs(clipped[f])) : 0.0;
    Eigen::VectorXcd smooth = clipped;
    for (int pass = 0; pass < o.smoothingPasses; ++pass) smooth = vertexToFace(faces, faceToVertex(faces, n, smooth));
    const Eigen::VectorXcd nu = clipped + step * (o.shrink * smooth - clipped);
    const Eigen::VectorXcd z = solver.map(nu, targets);
    ++r.solves;
    const bool usable = z.size() == n && allFinite(z) && foldedFaces(z).empty();
    const Eigen::VectorXcd zMu = usable ? beltramiCoefficient(domain, faces, z) : Eigen::VectorXcd();
    if (usable && meanAbs(zMu) < (1.0 - o.minGain) * energy) {
      map = z, mu = zMu, energy = meanAbs(zMu), ++r.kept;
      step = std::min(1.0, 2.0 * step);
    } else {
      step *= 0.5;
    }
  }
  r.meanMuAfter = energy;
  r.map = std::move(map);
  r.stats = solver.stats();
  return r;
}

} // namespace hepatica

#pragma once
// Lowers the distortion of a bijective planar map with some vertices held
// (FLASH after the landmark flow, docs/mapping.md "Session 6: FLASH on real
// pairs"): linear Beltrami solves whose coefficient is the map's own,
// smoothed and shrunk towards 0 (conformal), each kept only when the
// caller's fold test accepts it and it lowers the mean |mu|. The flow's
// maps are bijective but their distortion comes from the bumps' shape, not
// from the landmarks' demands; a solve with the landmarks hard spreads it.
#include <functional>
#include <vector>

#include "mapping/ConstrainedSystem.h"
#include "mapping/MappingGeometry.h"

namespace hepatica {

struct BeltramiRelaxationOptions {
  int maxSolves = 24;     // linear Beltrami solves tried (kept or not)
  double shrink = 0.5;    // the coefficient aimed at: the map's own, smoothed, times this
  int smoothingPasses = 2; // face -> vertex -> face averages of mu per solve
  double firstStep = 0.125; // fraction of the way from the map's coefficient to the one aimed at (larger ones fold the flow's maps)
  double minStep = 1.0 / 256;
  double minGain = 0.005; // a solve must lower the mean |mu| by this fraction to be kept
  double muBound = 0.999;
  SparseBackend backend = SparseBackend::Auto;
  FactorReuse factorReuse = FactorReuse{true, 1e-12, 40, 12};
};

struct BeltramiRelaxationResult {
  Eigen::VectorXcd map;
  int solves = 0, kept = 0;
  double meanMuBefore = 0.0, meanMuAfter = 0.0; // mean |mu| over the faces
  SolveStats stats;
};

/// `domain`, `faces`: the planar domain; `map`: a bijective map of it;
/// `held`: vertices kept at their image in `map`; `foldedFaces`: the faces
/// (indices into `faces`) a candidate map folds, however the caller tests it
/// (empty: acceptable).
BeltramiRelaxationResult relaxBeltrami(const Eigen::VectorXcd& domain, const Faces& faces, const std::vector<int>& held,
                                       Eigen::VectorXcd map, const std::function<std::vector<int>(const Eigen::VectorXcd&)>& foldedFaces,
                                       const BeltramiRelaxationOptions& options = {});

} // namespace hepatica

#pragma once
// A mean-shape atlas of livers (the reference liver the paper suggests for
// cross-individual projection): group-wise registration through the sphere.
//
//   1. The template is one liver (e.g. the medoid, shapeMedoid) with its landmarks.
//   2. Every liver's sphere is aligned to the template's at the landmarks
//      (FLASH, alignLivers); each template vertex then has a corresponding
//      position on every liver.
//   3. The corresponded vertex sets are Procrustes-aligned (similarity or
//      rigid, generalised: each to the running mean) and averaged on the
//      template's connectivity: the mean shape.
//   4. The mean is mapped to the sphere (conformal map) and becomes the
//      template of the next iteration; its landmarks keep the template's
//      vertex ids (the same connectivity, so the same anatomical vertex).
//   After the last iteration every liver is aligned once more to the final
//   mean: those correspondences (`alignments`) are what the atlas is used
//   through (annotations of its livers onto it, projections A -> atlas -> B).
//
// Why average corresponded vertices rather than pick one liver: a single
// reference carries its own shape into every projection through it; the mean
// of many livers is the shape each liver differs least from as a group.
//
//   std::vector<AtlasInput> in = {{&mapped1, lm1, "L1"}, …};
//   MeanShapeAtlas atlas = buildMeanShapeAtlas(in, shapeMedoid(meshes), {});
//   LiverCorrespondence a = alignToAtlas(atlas, mappedA, lmA), b = alignToAtlas(atlas, mappedB, lmB);
//   Matrix3Xr onB = throughAtlas(a, b, pointsOnA);
#include <string>
#include <vector>

#include "resection/projection/AnnotationTransfer.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

/// One liver of the atlas: its map and its landmarks (vertex ids, the same
/// anatomical points in the same order on every liver).
struct AtlasInput {
  const MappedLiver* liver = nullptr;
  std::vector<int> landmarks;
  std::string name;
};

/// FLASH with landmark weight 1: on real livers 10 often cannot unfold (docs/resection.md).
inline AlignmentOptions softAlignment() {
  AlignmentOptions a;
  a.gamma = 1.0;
  return a;
}

struct AtlasOptions {
  /// Rounds of align-average-remap (each adds one alignment per liver; the
  /// final alignment to the mean is one more).
  int iterations = 2;
  AlignmentOptions alignment = softAlignment();
  /// Similarity Procrustes (rotation, translation and isotropic scale; the
  /// mean gets the livers' mean centroid size). Off: rigid only, so a mean of
  /// livers of different size is their size average.
  bool scaling = true;
  int procrustesRounds = 5; ///< generalised Procrustes: re-align to the running mean this often
};

/// What happened to one input liver.
struct AtlasMember {
  std::string name;
  bool used = false;
  std::string reason;        ///< why it was refused ("" when used)
  double meanDistance = 0;   ///< mm: its corresponded vertices to the atlas's after Procrustes (final alignment)
  double rmsDistance = 0;    ///< the same, root mean square
  double scale = 1;          ///< Procrustes scale that took it onto the atlas
};

struct MeanShapeAtlas {
  MappedLiver atlas;          ///< the mean shape (template connectivity) and its conformal map
  std::vector<int> landmarks; ///< on the atlas: the template's landmark vertex ids
  size_t templateIndex = 0;
  int iterations = 0;         ///< completed align-average-remap rounds
  /// Mean vertex displacement of the mean shape per round (mm; the first from the template).
  std::vector<double> meanChange;
  std::vector<AtlasMember> members; ///< one per input, in input order
  /// Per input: its liver aligned to the final atlas (source = the liver,
  /// target = the atlas); empty legs for a refused liver.
  std::vector<ProjectionRoute> alignments;
  std::vector<std::string> warnings;
  int usedCount() const;
};

/// Builds the atlas. Throws std::invalid_argument for a template index out of
/// range, a template without a liver or landmarks, and when fewer than two
/// livers (template included) could be aligned. A liver without a map, with a
/// landmark count unlike the template's, a landmark id out of range, or an
/// alignment that fails is refused (AtlasMember::reason), not thrown.
/// Progress covers every alignment; Cancelled propagates.
MeanShapeAtlas buildMeanShapeAtlas(const std::vector<AtlasInput>& livers, size_t templateIndex,
                                   const AtlasOptions& options = {}, Progress& progress = noProgress());

/// The liver with the smallest mean centred surface distance to the others
/// (the symmetric mean closest-vertex distance after moving the centroids
/// together, every 4th vertex; mm). `pairwise` (optional) receives every
/// pair's distance, `meanDistance` each liver's mean. At least two meshes.
size_t shapeMedoid(const std::vector<const TriMesh*>& meshes, Eigen::MatrixXd* pairwise = nullptr,
                   std::vector<double>* meanDistance = nullptr);

/// A liver (not necessarily one of the atlas's) aligned to the atlas at its
/// landmarks (same order as the atlas's): source = the liver, target = the atlas.
/// Landmarks whose vertex repeats on either side are dropped from both.
ProjectionRoute alignToAtlas(const MeanShapeAtlas& atlas, const MappedLiver& liver, const std::vector<int>& landmarks,
                             const AlignmentOptions& options = softAlignment(), Progress& progress = noProgress());

/// Points on the target liver carried onto the atlas (pulled back through
/// the target's alignment) and from there onto the source liver: the
/// projection target -> atlas -> source, both livers aligned to the atlas.
Matrix3Xr throughAtlas(const ProjectionRoute& targetToAtlas, const ProjectionRoute& sourceToAtlas,
                       const Matrix3Xr& targetPoints);

/// Points given on each member liver (same count and order on each; one list
/// per input, empty for none) carried onto the atlas through the final
/// alignments: an AnnotationTransfer to fuse with fuseTransfers(atlas.atlas.mesh, …).
/// Refused members give empty transfers with their reason as the failure.
AnnotationTransfer annotationsOntoAtlas(const MeanShapeAtlas& atlas, const std::vector<std::vector<Vec3>>& pointsPerInput);

/// Landmark k is dropped from every list where its vertex repeats an earlier
/// one in any list (FLASH needs distinct constrained vertices); the lists stay
/// in correspondence.
void dropRepeatedLandmarks(std::vector<std::vector<int>*> lists);

} // namespace hepatica

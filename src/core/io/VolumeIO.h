#pragma once
// Reading and writing scalar volumes: DICOM series folders (GDCM, including
// JPEG 2000), NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) and MetaImage
// (.mha, .mhd). Geometry is LPS mm in the node's ImageGeometry; the voxel
// type of the file is kept.
#include <cstdint>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "io/IOCommon.h"

namespace hepatica {
class VolumeNode;
}

namespace hepatica::io {

struct VolumeReadOptions {
  /// DICOM folders with several series: the series to read (empty = the one
  /// with most slices).
  std::string seriesUID;
  /// Refuse images whose voxel data would exceed this many bytes (guards
  /// against corrupt headers declaring absurd sizes).
  std::uint64_t maxBytes = std::uint64_t(4) << 30;
};

struct DicomSeriesInfo {
  std::string uid;                 // SeriesInstanceUID
  std::string description;         // SeriesDescription (0008,103E), may be empty
  int sliceCount = 0;              // number of files in the series
  std::vector<std::string> files;  // sorted along the slice normal
};

/// Reads a volume file, a DICOM series folder or a single DICOM file (its
/// series in that folder). The node's name is the file stem (or the series
/// description).
vtkSmartPointer<VolumeNode> readVolume(const std::string& path, const VolumeReadOptions& options = {});

/// Every DICOM series in a folder (not recursive), most slices first.
std::vector<DicomSeriesInfo> listDicomSeries(const std::string& dir);

/// Writes .nii, .nii.gz, .nrrd, .nhdr (+ .raw.gz), .mha or .mhd (+ .zraw/.raw).
void writeVolume(const VolumeNode& volume, const std::string& path, const WriteOptions& options = {});

/// Extensions readVolume() accepts, for messages and file dialogs.
const std::vector<std::string>& volumeExtensions();

} // namespace hepatica::io

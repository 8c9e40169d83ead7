#pragma once
// The only bridge to ITK's image IO (implementation in ItkImageIO.cpp, the
// one translation unit that includes ITK). Images cross it as vtkImageData in
// voxel indices plus an ImageGeometry, so no ITK type leaks out.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "io/VolumeIO.h"
#include "scene/ImageGeometry.h"

namespace hepatica::io::detail {

struct RawImage {
  vtkSmartPointer<vtkImageData> image;  // origin 0, spacing 1; components interleaved
  ImageGeometry geometry;
  std::map<std::string, std::string> metadata;  // string key/value pairs (NRRD "key:=value")
};

/// NIfTI / NRRD / MetaImage chosen by extension. 3D only (a list axis in
/// NRRD becomes components). Throws IOError.
RawImage readImageFile(const std::string& path, std::uint64_t maxBytes);

/// NIfTI / NRRD / MetaImage chosen by the extension of `path` (written
/// directly; callers provide atomicity).
void writeImageFile(vtkImageData* image, const ImageGeometry& geometry, const std::string& path, bool compress,
                    const std::map<std::string, std::string>& metadata = {});

std::vector<DicomSeriesInfo> scanDicomFolder(const std::string& dir);
/// Reads one series (files as returned by scanDicomFolder); `path` names it in errors.
RawImage readDicomFiles(const std::vector<std::string>& files, const std::string& path, std::uint64_t maxBytes);

} // namespace hepatica::io::detail

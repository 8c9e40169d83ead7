#include "io/VolumeIO.h"

#include <algorithm>
#include <filesystem>

#include <vtkPointData.h>

#include "io/ItkImageIO.h"
#include "scene/VolumeNode.h"

namespace fs = std::filesystem;

namespace hepatica::io {

const std::vector<std::string>& volumeExtensions() {
  static const std::vector<std::string> e{".nii", ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".dcm"};
  return e;
}

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

const DicomSeriesInfo& pickSeries(const std::vector<DicomSeriesInfo>& all, const std::string& dir,
                                  const std::string& uid) {
  if (all.empty()) throw IOError(dir, "no DICOM series found in folder");
  if (uid.empty()) return all.front();  // sorted: most slices first
  for (auto& s : all)
    if (s.uid == uid) return s;
  throw IOError(dir, "DICOM series " + uid + " not found in folder");
}

/// The series in the file's folder that contains the file.
const DicomSeriesInfo& seriesOfFile(const std::vector<DicomSeriesInfo>& all, const std::string& file) {
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(file, ec);
  for (auto& s : all)
    for (auto& f : s.files)
      if (fs::weakly_canonical(f, ec) == target) return s;
  throw IOError(file, "not a readable DICOM image");
}

std::string stem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  const std::string ext = detail::fullExtension(path);
  return name.substr(0, name.size() - std::min(name.size(), ext.size()));
}

vtkSmartPointer<VolumeNode> makeNode(detail::RawImage raw, const std::string& name) {
  auto node = vtkSmartPointer<VolumeNode>::New();
  node->setName(name);
  node->setImageData(raw.image, raw.geometry);
  return node;
}

vtkSmartPointer<VolumeNode> readDicom(const std::string& path, const VolumeReadOptions& options) {
  std::error_code ec;
  const bool isDir = fs::is_directory(path, ec);
  const std::string dir = isDir ? path : fs::path(path).parent_path().string();
  const auto all = listDicomSeries(dir.empty() ? "." : dir);
  const DicomSeriesInfo& s = isDir ? pickSeries(all, path, options.seriesUID) : seriesOfFile(all, path);
  detail::RawImage raw = detail::readDicomFiles(s.files, path, options.maxBytes);
  std::string name = s.description.empty() ? fs::path(dir).filename().string() : s.description;
  auto node = makeNode(std::move(raw), name.empty() ? "DICOM" : name);
  node->setAttribute("DICOM.SeriesInstanceUID", s.uid);
  return node;
}

} // namespace

std::vector<DicomSeriesInfo> listDicomSeries(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw IOError(dir, "file not found");
  if (!fs::is_directory(dir, ec)) throw IOError(dir, "not a folder");
  return detail::scanDicomFolder(dir);
}

vtkSmartPointer<VolumeNode> readVolume(const std::string& path, const VolumeReadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path, "file not found");
  const std::string ext = detail::fullExtension(path);
  if (fs::is_directory(path, ec) || ext == ".dcm") return readDicom(path, options);
  if (ext == ".seg.nrrd" || ext == ".seg.nhdr" || std::find(volumeExtensions().begin(), volumeExtensions().end(), ext) != volumeExtensions().end())
    return makeNode(detail::readImageFile(path, options.maxBytes), stem(path));
  throw IOError(path, "unsupported volume extension '" + ext + "' (supported: " + joined(volumeExtensions()) +
                          ", or a DICOM folder)");
}

void writeVolume(const VolumeNode& volume, const std::string& path, const WriteOptions& options) {
  const std::string ext = detail::fullExtension(path);
  if (ext == ".dcm" || std::find(volumeExtensions().begin(), volumeExtensions().end(), ext) == volumeExtensions().end())
    throw IOError(path, "unsupported volume extension '" + ext + "' for writing (supported: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd)");
  vtkImageData* img = volume.imageData();
  if (!img || !img->GetPointData()->GetScalars() || img->GetNumberOfPoints() == 0)
    throw IOError(path, "volume '" + volume.name() + "' has no voxel data");
  detail::AtomicWrite w(path, options);
  detail::writeImageFile(img, volume.geometry(), w.tempPath(), options.compress);
  w.commit();
}

} // namespace hepatica::io

// The one translation unit that includes ITK (its templates compile slowly).
// Uses ImageIOBase objects directly, without itk::Image templates, so the
// file's voxel type passes through unchanged into a vtkImageData buffer.
#include "io/ItkImageIO.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>

#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImageIOBase.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkObject.h>
#include <zlib.h>

#include "scene/VectorMath.h"
#include "util/HugePageAllocator.h"

namespace fs = std::filesystem;

namespace hepatica::io::detail {

namespace {

using IOComp = itk::IOComponentEnum;

/// ITK and GDCM print warnings to the console; readers report through IOError instead.
void silenceToolkits() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::Object::GlobalWarningDisplayOff();
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
  });
}

int vtkTypeOf(IOComp c) {
  switch (c) {
  case IOComp::UCHAR: return VTK_UNSIGNED_CHAR;
  case IOComp::CHAR: return VTK_SIGNED_CHAR;
  case IOComp::USHORT: return VTK_UNSIGNED_SHORT;
  case IOComp::SHORT: return VTK_SHORT;
  case IOComp::UINT: return VTK_UNSIGNED_INT;
  case IOComp::INT: return VTK_INT;
  case IOComp::ULONG: return sizeof(unsigned long) == 8 ? VTK_UNSIGNED_LONG_LONG : VTK_UNSIGNED_INT;
  case IOComp::LONG: return sizeof(long) == 8 ? VTK_LONG_LONG : VTK_INT;
  case IOComp::ULONGLONG: return VTK_UNSIGNED_LONG_LONG;
  case IOComp::LONGLONG: return VTK_LONG_LONG;
  case IOComp::FLOAT: return VTK_FLOAT;
  case IOComp::DOUBLE: return VTK_DOUBLE;
  default: return -1;
  }
}

IOComp itkTypeOf(int vtkType) {
  switch (vtkType) {
  case VTK_UNSIGNED_CHAR: return IOComp::UCHAR;
  case VTK_SIGNED_CHAR:
  case VTK_CHAR: return IOComp::CHAR;
  case VTK_UNSIGNED_SHORT: return IOComp::USHORT;
  case VTK_SHORT: return IOComp::SHORT;
  case VTK_UNSIGNED_INT: return IOComp::UINT;
  case VTK_INT: return IOComp::INT;
  case VTK_LONG: return sizeof(long) == 8 ? IOComp::LONGLONG : IOComp::INT;
  case VTK_UNSIGNED_LONG: return sizeof(long) == 8 ? IOComp::ULONGLONG : IOComp::UINT;
  case VTK_LONG_LONG: return IOComp::LONGLONG;
  case VTK_UNSIGNED_LONG_LONG: return IOComp::ULONGLONG;
  case VTK_FLOAT: return IOComp::FLOAT;
  case VTK_DOUBLE: return IOComp::DOUBLE;
  default: return IOComp::UNKNOWNCOMPONENTTYPE;
  }
}

/// ITK descriptions can span lines; keep the first meaningful one.
std::string cleanMessage(const std::string& m) {
  std::string s = m;
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? std::string("unreadable image") : s;
}

itk::ImageIOBase::Pointer makeIO(const std::string& path) {
  const std::string ext = fullExtension(path);
  if (ext == ".nii" || ext == ".nii.gz") return itk::NiftiImageIO::New().GetPointer();
  if (ext == ".nrrd" || ext == ".nhdr" || ext == ".seg.nrrd" || ext == ".seg.nhdr") return itk::NrrdImageIO::New().GetPointer();
  if (ext == ".mha" || ext == ".mhd") {
    auto io = itk::MetaImageIO::New();
    io->SetDoublePrecision(17);  // exact geometry on round trip
    return io.GetPointer();
  }
  throw IOError(path, "unsupported image extension '" + ext + "' (supported: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd)");
}

std::string sizeText(const std::vector<size_t>& dims) {
  std::string s;
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s;
}

/// Voxel-grid dimensions of a file, checked to be a 3D image (trailing
/// size-1 axes allowed).
std::vector<size_t> volumeDimensions(itk::ImageIOBase* io, const std::string& path) {
  std::vector<size_t> dims;
  for (unsigned i = 0; i < io->GetNumberOfDimensions(); ++i) dims.push_back(io->GetDimensions(i));
  if (dims.size() < 3)
    throw IOError(path, "is a " + std::to_string(dims.size()) + "D image (" + sizeText(dims) + "); a 3D volume is needed");
  for (size_t i = 3; i < dims.size(); ++i)
    if (dims[i] != 1) throw IOError(path, "is a " + std::to_string(dims.size()) + "D image (" + sizeText(dims) + "); only 3D volumes are supported");
  for (size_t i = 0; i < 3; ++i)
    if (dims[i] == 0) throw IOError(path, "image has an empty dimension (" + sizeText(dims) + ")");
  return dims;
}

ImageGeometry geometryOf(itk::ImageIOBase* io) {
  ImageGeometry g;
  const unsigned nd = std::min(3u, io->GetNumberOfDimensions());
  for (unsigned c = 0; c < nd; ++c) {
    g.origin[c] = io->GetOrigin(c);
    g.spacing[c] = io->GetSpacing(c);
    std::vector<double> d = io->GetDirection(c);
    for (unsigned r = 0; r < 3; ++r) g.direction[r][c] = r < d.size() ? d[r] : (r == c);
  }
  return g;
}

void checkGeometry(const ImageGeometry& g, const std::string& path) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(g.origin[i]) || !std::isfinite(g.spacing[i]) || g.spacing[i] <= 0)
      throw IOError(path, "invalid geometry (origin or spacing not finite/positive)");
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(g.direction[i][j])) throw IOError(path, "invalid geometry (direction not finite)");
  }
}

std::uint64_t voxelBytes(const std::vector<size_t>& dims, itk::ImageIOBase* io) {
  long double n = io->GetNumberOfComponents() * static_cast<long double>(io->GetComponentSize());
  for (size_t i = 0; i < 3; ++i) n *= dims[i];
  return n > 1.8e19L ? UINT64_MAX : static_cast<std::uint64_t>(n);
}

vtkSmartPointer<vtkImageData> allocate(const std::vector<size_t>& dims, int vtkType, int comps, std::uint64_t bytes,
                                       std::uint64_t maxBytes, const std::string& path) {
  if (bytes > maxBytes || dims[0] > INT32_MAX || dims[1] > INT32_MAX || dims[2] > INT32_MAX)
    throw IOError(path, "declared image size " + sizeText({dims[0], dims[1], dims[2]}) + " (" + std::to_string(bytes) +
                            " bytes) exceeds the limit of " + std::to_string(maxBytes) + " bytes");
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(int(dims[0]), int(dims[1]), int(dims[2]));
  try {
    img->AllocateScalars(vtkType, comps);
  } catch (const std::bad_alloc&) {
    throw IOError(path, "out of memory allocating " + std::to_string(bytes) + " bytes");
  }
  if (!img->GetScalarPointer()) throw IOError(path, "out of memory allocating " + std::to_string(bytes) + " bytes");
  // Before the reader first touches it: a 512 x 512 x 200 CT is 25k page faults on 4 KiB pages.
  adviseHugePages(img->GetScalarPointer(), size_t(bytes));
  return img;
}

itk::ImageIORegion fullRegion(itk::ImageIOBase* io) {
  itk::ImageIORegion region(io->GetNumberOfDimensions());
  for (unsigned i = 0; i < io->GetNumberOfDimensions(); ++i) {
    region.SetIndex(i, 0);
    region.SetSize(i, io->GetDimensions(i));
  }
  return region;
}

std::map<std::string, std::string> stringMetadata(itk::ImageIOBase* io) {
  std::map<std::string, std::string> out;
  const itk::MetaDataDictionary& dict = io->GetMetaDataDictionary();
  for (const std::string& key : dict.GetKeys()) {
    std::string value;
    if (itk::ExposeMetaData<std::string>(dict, key, value)) out[key] = value;
  }
  return out;
}

// --- NIfTI header peek ------------------------------------------------------
// ITK may take the qform; the sform (when present and rigid) is preferred
// here, as in Slicer. Also gives the data offset for a truncation check.
struct NiftiPeek {
  bool valid = false;
  short sformCode = 0;
  float srow[3][4] = {};
  float voxOffset = 0;
};

template <class T> T swapped(T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::reverse(b, b + sizeof(T));
  std::memcpy(&v, b, sizeof(T));
  return v;
}

NiftiPeek peekNifti(const std::string& path) {
  NiftiPeek p;
  unsigned char h[348];
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return p;
  const int n = gzread(f, h, sizeof(h));
  gzclose(f);
  if (n != int(sizeof(h))) return p;
  int32_t size;
  std::memcpy(&size, h, 4);
  const bool swap = size != 348;
  if (swap && swapped(size) != 348) return p;  // NIfTI-2 or not NIfTI: leave it to ITK
  auto rd = [&](auto& v, int offset) {
    std::memcpy(&v, h + offset, sizeof(v));
    if (swap) v = swapped(v);
  };
  rd(p.sformCode, 254);
  rd(p.voxOffset, 108);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) rd(p.srow[r][c], 280 + 16 * r + 4 * c);
  p.valid = true;
  return p;
}

/// ITK's NIfTI reader aborts (vnl assert) on non-finite geometry fields.
void checkNiftiFinite(const std::string& path) {
  unsigned char h[348];
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return;
  const int n = gzread(f, h, sizeof(h));
  gzclose(f);
  if (n != int(sizeof(h))) return;  // ITK reports short headers itself
  int32_t size;
  std::memcpy(&size, h, 4);
  const bool swap = size != 348;
  auto finite = [&](int offset) {
    float v;
    std::memcpy(&v, h + offset, 4);
    if (swap) v = swapped(v);
    return std::isfinite(v);
  };
  for (int off = 76; off < 108; off += 4)  // pixdim[8]
    if (!finite(off)) throw IOError(path, "invalid NIfTI header (non-finite voxel size)");
  for (int off = 256; off < 328; off += 4)  // quatern_b..qoffset_z, srow_x..z
    if (!finite(off)) throw IOError(path, "invalid NIfTI header (non-finite orientation)");
}

/// Geometry from the sform (RAS -> LPS) when it is a rotation times a scale.
bool sformGeometry(const NiftiPeek& p, ImageGeometry& g) {
  if (!p.valid || p.sformCode <= 0) return false;
  ImageGeometry s;
  const double flip[3] = {-1, -1, 1};
  for (int c = 0; c < 3; ++c) {
    double len = 0;
    for (int r = 0; r < 3; ++r) len += double(p.srow[r][c]) * p.srow[r][c];
    len = std::sqrt(len);
    if (!(len > 0) || !std::isfinite(len)) return false;
    s.spacing[c] = len;
    for (int r = 0; r < 3; ++r) s.direction[r][c] = flip[r] * p.srow[r][c] / len;
  }
  for (int r = 0; r < 3; ++r) s.origin[r] = flip[r] * p.srow[r][3];
  for (int a = 0; a < 3; ++a)  // reject shear: columns must be orthogonal
    for (int b = a + 1; b < 3; ++b) {
      double dot = 0;
      for (int r = 0; r < 3; ++r) dot += s.direction[r][a] * s.direction[r][b];
      if (std::abs(dot) > 1e-4) return false;
    }
  // The sform is float; keep ITK's (double) values where they agree to float precision.
  if (s.approxEquals(g, 1e-4)) return true;
  g = s;
  return true;
}

void checkNiftiSize(const std::string& path, const NiftiPeek& p, std::uint64_t bytes) {
  if (!p.valid || fullExtension(path) != ".nii") return;
  std::error_code ec;
  const auto fileSize = fs::file_size(path, ec);
  const auto offset = static_cast<std::uint64_t>(std::max(0.0f, p.voxOffset));
  if (!ec && fileSize < offset + bytes)
    throw IOError(path, "truncated file (expected " + std::to_string(bytes) + " bytes of voxel data, found " +
                            std::to_string(fileSize > offset ? fileSize - offset : 0) + ")");
}

RawImage readWithIO(itk::ImageIOBase* io, const std::string& path, std::uint64_t maxBytes) {
  io->SetFileName(path);
  if (dynamic_cast<itk::NiftiImageIO*>(io)) checkNiftiFinite(path);
  if (!io->CanReadFile(path.c_str())) throw IOError(path, "not a valid " + std::string(io->GetNameOfClass()) + " file (bad or unrecognised header)");
  io->ReadImageInformation();
  const std::vector<size_t> dims = volumeDimensions(io, path);
  const int vtkType = vtkTypeOf(io->GetComponentType());
  if (vtkType < 0) throw IOError(path, "unsupported voxel type " + io->GetComponentTypeAsString(io->GetComponentType()));
  const std::uint64_t bytes = voxelBytes(dims, io);
  const bool nifti = dynamic_cast<itk::NiftiImageIO*>(io) != nullptr;
  NiftiPeek peek = nifti ? peekNifti(path) : NiftiPeek{};
  checkNiftiSize(path, peek, bytes);
  RawImage out;
  out.image = allocate(dims, vtkType, int(io->GetNumberOfComponents()), bytes, maxBytes, path);
  io->SetIORegion(fullRegion(io));
  io->Read(out.image->GetScalarPointer());
  out.geometry = geometryOf(io);
  if (nifti) sformGeometry(peek, out.geometry);
  checkGeometry(out.geometry, path);
  out.metadata = stringMetadata(io);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  size_t b = s.find_first_not_of(' ');
  return b == std::string::npos ? std::string() : s.substr(b);
}

} // namespace

RawImage readImageFile(const std::string& path, std::uint64_t maxBytes) {
  silenceToolkits();
  requireReadableFile(path);
  itk::ImageIOBase::Pointer io = makeIO(path);
  try {
    return readWithIO(io, path, maxBytes);
  } catch (const IOError&) {
    throw;
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path, "cannot read image: " + cleanMessage(e.GetDescription()));
  } catch (const std::bad_alloc&) {
    throw IOError(path, "out of memory while reading image");
  } catch (const std::exception& e) {
    throw IOError(path, std::string("cannot read image: ") + e.what());
  }
}

void writeImageFile(vtkImageData* image, const ImageGeometry& g, const std::string& path, bool compress,
                    const std::map<std::string, std::string>& metadata) {
  silenceToolkits();
  itk::ImageIOBase::Pointer io = makeIO(path);
  const IOComp type = itkTypeOf(image->GetScalarType());
  if (type == IOComp::UNKNOWNCOMPONENTTYPE) throw IOError(path, std::string("cannot write voxel type ") + image->GetScalarTypeAsString());
  int dims[3];
  image->GetDimensions(dims);
  io->SetNumberOfDimensions(3);
  for (unsigned c = 0; c < 3; ++c) {
    io->SetDimensions(c, dims[c]);
    io->SetSpacing(c, g.spacing[c]);
    io->SetOrigin(c, g.origin[c]);
    io->SetDirection(c, std::vector<double>{g.direction[0][c], g.direction[1][c], g.direction[2][c]});
  }
  const int comps = image->GetNumberOfScalarComponents();
  io->SetComponentType(type);
  io->SetNumberOfComponents(comps);
  io->SetPixelType(comps > 1 ? itk::IOPixelEnum::VECTOR : itk::IOPixelEnum::SCALAR);
  itk::MetaDataDictionary& dict = io->GetMetaDataDictionary();
  for (const auto& [k, v] : metadata) itk::EncapsulateMetaData<std::string>(dict, k, v);
  io->SetIORegion(fullRegion(io));
  io->SetFileName(path);
  io->SetUseCompression(compress);
  try {
    io->WriteImageInformation();
    io->Write(image->GetScalarPointer());
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path, "cannot write image: " + cleanMessage(e.GetDescription()));
  }
}

std::vector<DicomSeriesInfo> scanDicomFolder(const std::string& dir) {
  silenceToolkits();
  std::vector<DicomSeriesInfo> out;
  try {
    auto names = itk::GDCMSeriesFileNames::New();
    names->SetUseSeriesDetails(false);  // series = SeriesInstanceUID, as the user sees it
    names->SetLoadSequences(false);
    names->SetDirectory(dir);
    for (const std::string& uid : names->GetSeriesUIDs()) {
      DicomSeriesInfo info;
      info.uid = uid;
      info.files = names->GetFileNames(uid);
      info.sliceCount = int(info.files.size());
      if (!info.files.empty()) {
        auto io = itk::GDCMImageIO::New();
        io->SetFileName(info.files.front());
        try {
          io->ReadImageInformation();
          std::string desc;
          if (io->GetValueFromTag("0008|103e", desc)) info.description = trim(desc);
        } catch (const itk::ExceptionObject&) {
          // description stays empty; reading the series reports the problem
        }
      }
      out.push_back(std::move(info));
    }
  } catch (const itk::ExceptionObject& e) {
    throw IOError(dir, "cannot scan DICOM folder: " + cleanMessage(e.GetDescription()));
  }
  std::stable_sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.sliceCount > b.sliceCount; });
  return out;
}

namespace {

struct Slice {
  std::string file;
  ImageGeometry geometry;
  double position = 0;  // along the slice normal
};

/// Reads one DICOM file's header; returns its in-plane size and type.
Slice sliceInfo(itk::GDCMImageIO* io, const std::string& file, std::vector<size_t>& dims, IOComp& type, int& comps) {
  io->SetFileName(file);
  io->ReadImageInformation();
  dims.clear();
  for (unsigned i = 0; i < io->GetNumberOfDimensions(); ++i) dims.push_back(io->GetDimensions(i));
  while (dims.size() < 3) dims.push_back(1);
  type = io->GetComponentType();
  comps = int(io->GetNumberOfComponents());
  Slice s;
  s.file = file;
  s.geometry = geometryOf(io);
  return s;
}

/// Sorts the slices along the normal and derives the slice step from the
/// first and last positions (as ITK's series reader does).
ImageGeometry seriesGeometry(std::vector<Slice>& slices, const std::string& path) {
  ImageGeometry g = slices.front().geometry;
  const Vec3 normal{g.direction[0][2], g.direction[1][2], g.direction[2][2]};
  for (auto& s : slices) s.position = dot(s.geometry.origin, normal);
  std::stable_sort(slices.begin(), slices.end(), [](auto& a, auto& b) { return a.position < b.position; });
  for (size_t i = 1; i < slices.size(); ++i)
    if (std::abs(slices[i].position - slices[i - 1].position) < 1e-4)
      throw IOError(path, "two slices at the same position (" + slices[i - 1].file + ", " + slices[i].file + ")");
  g.origin = slices.front().geometry.origin;
  if (slices.size() > 1) g.spacing[2] = (slices.back().position - slices.front().position) / double(slices.size() - 1);
  return g;
}

} // namespace

RawImage readDicomFiles(const std::vector<std::string>& files, const std::string& path, std::uint64_t maxBytes) {
  silenceToolkits();
  if (files.empty()) throw IOError(path, "no DICOM files in series");
  try {
    auto io = itk::GDCMImageIO::New();
    std::vector<Slice> slices;
    std::vector<size_t> dims, firstDims;
    IOComp type = IOComp::UNKNOWNCOMPONENTTYPE, firstType = type;
    int comps = 1, firstComps = 1;
    for (const auto& f : files) {
      slices.push_back(sliceInfo(io, f, dims, type, comps));
      if (slices.size() == 1) {
        firstDims = dims, firstType = type, firstComps = comps;
      } else if (dims != firstDims || type != firstType || comps != firstComps) {
        throw IOError(path, "slices differ in size or voxel type (" + f + ")");
      }
    }
    if (files.size() > 1 && firstDims[2] != 1) throw IOError(path, "series mixes multi-frame files");
    const int vtkType = vtkTypeOf(firstType);
    if (vtkType < 0) throw IOError(path, "unsupported DICOM voxel type");
    ImageGeometry g = files.size() > 1 ? seriesGeometry(slices, path) : slices.front().geometry;
    std::vector<size_t> volDims{firstDims[0], firstDims[1], files.size() > 1 ? files.size() : firstDims[2]};
    const std::uint64_t sliceBytes = std::uint64_t(firstDims[0]) * firstDims[1] * firstDims[2] * firstComps * io->GetComponentSize();
    RawImage out;
    out.image = allocate(volDims, vtkType, firstComps, sliceBytes * slices.size(), maxBytes, path);
    auto* dst = static_cast<char*>(out.image->GetScalarPointer());
    for (size_t i = 0; i < slices.size(); ++i) {
      io->SetFileName(slices[i].file);
      io->ReadImageInformation();
      io->SetIORegion(fullRegion(io));
      io->Read(dst + i * sliceBytes);
    }
    checkGeometry(g, path);
    out.geometry = g;
    std::string desc;
    io->SetFileName(slices.front().file);
    io->ReadImageInformation();
    if (io->GetValueFromTag("0008|103e", desc)) out.metadata["SeriesDescription"] = trim(desc);
    if (io->GetValueFromTag("0020|000e", desc)) out.metadata["SeriesInstanceUID"] = trim(desc);
    return out;
  } catch (const IOError&) {
    throw;
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path, "cannot read DICOM series: " + cleanMessage(e.GetDescription()));
  } catch (const std::bad_alloc&) {
    throw IOError(path, "out of memory while reading DICOM series");
  } catch (const std::exception& e) {
    throw IOError(path, std::string("cannot read DICOM series: ") + e.what());
  }
}

} // namespace hepatica::io::detail

#include "io/ModelIO.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDataSetReader.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkErrorCode.h>
#include <vtkCellData.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "scene/ModelNode.h"

namespace fs = std::filesystem;

namespace hepatica::io {

const std::vector<std::string>& modelExtensions() {
  static const std::vector<std::string> e{".vtk", ".vtp", ".stl", ".obj", ".ply"};
  return e;
}

namespace {

std::string supportedText() { return "supported: .vtk, .vtp, .stl, .obj, .ply"; }

/// Runs a reader and fails on any VTK error it (or its helpers) reported.
vtkSmartPointer<vtkDataObject> runReader(vtkAlgorithm* reader, const std::string& path) {
  detail::VtkErrorCapture capture;
  capture.watch(reader);
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw IOError(path, "out of memory while reading mesh (corrupt size in header?)");
  }
  if (capture.hasError()) throw IOError(path, "cannot read mesh: " + capture.firstError());
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
    throw IOError(path, std::string("cannot read mesh: ") + vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
  return reader->GetOutputDataObject(0);
}

vtkSmartPointer<vtkPolyData> asPolyData(vtkDataObject* data, const std::string& path) {
  if (auto* poly = vtkPolyData::SafeDownCast(data)) {
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->ShallowCopy(poly);
    return copy;
  }
  auto* ds = vtkDataSet::SafeDownCast(data);
  if (!ds) throw IOError(path, "file holds no mesh");
  // Volumetric meshes (e.g. tetrahedral unstructured grids): keep the outer surface.
  auto surface = vtkSmartPointer<vtkDataSetSurfaceFilter>::New();
  surface->SetInputData(ds);
  return vtkPolyData::SafeDownCast(runReader(surface, path));
}

vtkSmartPointer<vtkAlgorithm> makeReader(const std::string& ext, const std::string& path) {
  vtkSmartPointer<vtkAlgorithm> r;
  if (ext == ".vtk") {
    auto x = vtkSmartPointer<vtkDataSetReader>::New();
    x->SetFileName(path.c_str());
    x->ReadAllScalarsOn(), x->ReadAllVectorsOn(), x->ReadAllNormalsOn(), x->ReadAllTCoordsOn(), x->ReadAllFieldsOn();
    r = x;
  } else if (ext == ".vtp") {
    auto x = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    x->SetFileName(path.c_str());
    if (!x->CanReadFile(path.c_str())) throw IOError(path, "not a VTK XML PolyData file");
    r = x;
  } else if (ext == ".stl") {
    auto x = vtkSmartPointer<vtkSTLReader>::New();
    x->SetFileName(path.c_str());
    r = x;
  } else if (ext == ".obj") {
    auto x = vtkSmartPointer<vtkOBJReader>::New();
    x->SetFileName(path.c_str());
    r = x;
  } else if (ext == ".ply") {
    auto x = vtkSmartPointer<vtkPLYReader>::New();
    x->SetFileName(path.c_str());
    if (!vtkPLYReader::CanReadFile(path.c_str())) throw IOError(path, "not a PLY file (bad header)");
    r = x;
  } else {
    throw IOError(path, "unsupported mesh extension '" + ext + "' (" + supportedText() + ")");
  }
  return r;
}

// --- header sanity checks -----------------------------------------------------
// VTK's STL, PLY and legacy readers trust the counts in a header: a tiny file
// declaring billions of elements makes them allocate or loop for minutes.
// Compare the declared counts with the bytes actually present first.

std::uintmax_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : n;
}

void requireBytes(const std::string& path, long double needed, std::uintmax_t available, const std::string& what) {
  if (needed > static_cast<long double>(available))
    throw IOError(path, "truncated file (header declares " + what + ", needing at least " +
                            std::to_string(static_cast<unsigned long long>(std::min(needed, 1.8e19L))) + " bytes; found " +
                            std::to_string(available) + ")");
}

std::string wholeFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Text formats with NUL bytes crash or stall VTK's parsers (found by fuzzing).
void requireNoNul(const std::string& text, const std::string& path) {
  if (text.find('\0') != std::string::npos) throw IOError(path, "text file contains binary (NUL) bytes");
}

void checkStl(const std::string& path) {
  const std::string head = detail::readPrefix(path, 84);
  const std::uintmax_t size = fileSize(path);
  // Like VTK, treat the file as binary as soon as its start holds non-text bytes.
  const std::string start = detail::readPrefix(path, 256);
  const bool text = std::all_of(start.begin(), start.end(), [](char c) { return (unsigned char)c >= 32 ? (unsigned char)c < 127 : std::isspace((unsigned char)c) != 0; });
  const bool ascii = text && detail::lower(head.substr(0, 5)) == "solid" && detail::readPrefix(path, 512).find("facet") != std::string::npos;
  if (ascii) return requireNoNul(wholeFile(path), path);
  if (head.size() < 84) throw IOError(path, "truncated file (binary STL shorter than its 84-byte header)");
  uint32_t n;
  std::memcpy(&n, head.data() + 80, 4);
  requireBytes(path, 84.0L + 50.0L * n, size, std::to_string(n) + " triangles");
}

int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyProperty {
  std::string name;
  int size = 0;       // scalar size, or the list's item size
  int countSize = 0;  // > 0 for lists
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

std::vector<PlyElement> parsePlyHeader(const std::string& header, std::string& format, const std::string& path) {
  std::vector<PlyElement> elements;
  std::istringstream in(header);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string key, a, b, c;
    w >> key >> a >> b >> c;
    if (key == "format") {
      format = a;
    } else if (key == "element") {
      char* end = nullptr;
      const unsigned long long n = std::strtoull(b.c_str(), &end, 10);
      if (b.empty() || *end || b[0] == '-') throw IOError(path, "bad PLY element count '" + b + "'");
      elements.push_back({a, n, {}});
    } else if (key == "property") {
      if (elements.empty()) throw IOError(path, "PLY property before any element");
      PlyProperty p;
      if (a == "list") p.countSize = plyTypeSize(b), p.size = plyTypeSize(c), w >> p.name;
      else p.size = plyTypeSize(a), p.name = b;
      if (p.size == 0 || (a == "list" && p.countSize == 0)) throw IOError(path, "unsupported PLY property type in '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  for (const auto& e : elements)
    if (e.name == "face" && !std::any_of(e.props.begin(), e.props.end(), [](auto& p) { return p.countSize > 0 && (p.name == "vertex_indices" || p.name == "vertex_index"); }))
      throw IOError(path, "PLY face element without a vertex_indices list");  // VTK's reader crashes on these
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw IOError(path, "unknown PLY format '" + format + "'");
  return elements;
}

std::uint64_t plyListCount(const unsigned char* p, int size, bool bigEndian) {
  std::uint64_t v = 0;
  for (int k = 0; k < size; ++k) v |= std::uint64_t(p[bigEndian ? k : size - 1 - k]) << (8 * (size - 1 - k));
  return v;  // list counts are unsigned in practice; a huge value fails the bounds check
}

/// Walks every binary element so that list lengths never run past the data
/// (VTK's PLY code reads past the end and crashes on such files).
void walkBinaryPly(const std::vector<PlyElement>& elements, const std::string& data, bool bigEndian, const std::string& path) {
  size_t pos = 0;
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  for (const auto& e : elements)
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const auto& p : e.props) {
        if (p.countSize == 0) {
          pos += p.size;
        } else {
          if (pos + p.countSize > data.size()) break;
          pos += p.countSize + plyListCount(bytes + pos, p.countSize, bigEndian) * p.size;
        }
        if (pos > data.size())
          throw IOError(path, "truncated file (PLY element '" + e.name + "' " + std::to_string(i) + " runs past the end of the data)");
      }
}

/// ASCII: one element per line with exactly the declared number of values.
void walkAsciiPly(const std::vector<PlyElement>& elements, const std::string& data, const std::string& path) {
  std::istringstream in(data);
  std::string line;
  for (const auto& e : elements)
    for (std::uint64_t i = 0; i < e.count; ++i) {
      do {
        if (!std::getline(in, line)) throw IOError(path, "truncated file (PLY element '" + e.name + "' " + std::to_string(i) + " missing)");
      } while (line.find_first_not_of(" \t\r") == std::string::npos);
      std::istringstream w(line);
      std::vector<double> values;
      for (double v; w >> v;) values.push_back(v);
      size_t k = 0;
      for (const auto& p : e.props) {
        if (k >= values.size()) throw IOError(path, "PLY element '" + e.name + "' " + std::to_string(i) + " has too few values");
        k += p.countSize ? 1 + static_cast<size_t>(std::max(0.0, values[k])) : 1;
      }
      if (k != values.size()) throw IOError(path, "PLY element '" + e.name + "' " + std::to_string(i) + " has a wrong number of values");
    }
}

void checkPly(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t end = all.find("end_header");
  if (end == std::string::npos) throw IOError(path, "not a PLY file (no end_header)");
  size_t dataStart = all.find('\n', end);
  dataStart = dataStart == std::string::npos ? all.size() : dataStart + 1;
  std::string format;
  const auto elements = parsePlyHeader(all.substr(0, end), format, path);
  long double minBytes = 0;
  for (const auto& e : elements) {
    long double per = 0;
    for (const auto& p : e.props) per += p.countSize ? p.countSize : p.size;
    minBytes += per * e.count / (format == "ascii" ? 4 : 1);
  }
  requireBytes(path, minBytes, all.size() - dataStart, "element counts");
  const std::string data = all.substr(dataStart);
  if (format == "ascii") walkAsciiPly(elements, data, path);
  else walkBinaryPly(elements, data, format == "binary_big_endian", path);
}

int vtkTypeSize(const std::string& t) {
  if (t == "double" || t == "vtktypeint64" || t == "vtktypeuint64" || t == "long") return 8;
  if (t == "short" || t == "unsigned_short") return 2;
  if (t == "char" || t == "unsigned_char" || t == "bit") return 1;
  return 4;
}

void checkLegacyVtk(const std::string& path) {
  const std::string head = detail::readPrefix(path, 4096);
  const bool binary = head.find("\nBINARY") != std::string::npos;
  if (!binary) requireNoNul(wholeFile(path), path);
  const size_t pos = head.find("\nPOINTS ");
  if (pos == std::string::npos) return;
  std::istringstream w(head.substr(pos + 8, 64));
  long double n = 0;
  std::string type;
  w >> n >> type;
  requireBytes(path, n * 3 * (binary ? vtkTypeSize(type) : 2), fileSize(path) - std::min<std::uintmax_t>(fileSize(path), pos),
               std::to_string(static_cast<unsigned long long>(std::min(n, 1.8e19L))) + " points");
}

/// Every face/line index must name an existing v/vt/vn (vtkOBJReader
/// dereferences missing texture coordinates).
void checkObj(const std::string& path) {
  const std::string text = wholeFile(path);
  requireNoNul(text, path);
  std::istringstream in(text);
  std::string line;
  long long nv = 0, nvt = 0, nvn = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream w(line);
    std::string key, item;
    w >> key;
    if (key == "v") ++nv;
    else if (key == "vt") ++nvt;
    else if (key == "vn") ++nvn;
    if (key != "f" && key != "l" && key != "p") continue;
    while (w >> item) {
      const long long counts[3] = {nv, nvt, nvn};
      std::istringstream parts(item);
      std::string part;
      for (int k = 0; k < 3 && std::getline(parts, part, '/'); ++k) {
        if (part.empty() && k > 0) continue;
        char* end = nullptr;
        const long long idx = std::strtoll(part.c_str(), &end, 10);
        if (part.empty() || *end || idx == 0 || idx > counts[k] || idx < -counts[k])
          throw IOError(path, "line " + std::to_string(n) + ": face refers to a missing vertex, texture coordinate or normal ('" + item + "')");
      }
    }
  }
}

/// PLY headers may only hold the keywords of the format (VTK's PLY parser
/// crashes on others).
void checkPlyKeywords(const std::string& path) {
  const std::string head = detail::readPrefix(path, 64 * 1024);
  const size_t end = head.find("end_header");
  if (end == std::string::npos) throw IOError(path, "not a PLY file (no end_header)");
  requireNoNul(head.substr(0, end), path);
  std::istringstream in(head.substr(0, end));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (!key.empty() && key != "ply" && key != "format" && key != "comment" && key != "obj_info" && key != "element" && key != "property")
      throw IOError(path, "unexpected PLY header line '" + line + "'");
  }
}

/// VTK XML: counts far beyond what the file could hold (even compressed)
/// make the reader allocate or loop for minutes.
void checkVtp(const std::string& path) {
  const std::string head = detail::readPrefix(path, 64 * 1024);
  const long double limit = 1100.0L * fileSize(path) + (1 << 20);  // zlib cannot exceed ~1032:1
  for (const char* attr : {"NumberOfPoints=\"", "NumberOfPolys=\"", "NumberOfLines=\"", "NumberOfStrips=\"", "NumberOfVerts=\""}) {
    for (size_t pos = head.find(attr); pos != std::string::npos; pos = head.find(attr, pos + 1)) {
      const long double n = std::strtold(head.c_str() + pos + std::strlen(attr), nullptr);
      if (n < 0 || n * 4 > limit) throw IOError(path, "header declares " + std::string(attr).substr(0, std::strlen(attr) - 2) + " far beyond the file's content");
    }
  }
}

void checkDeclaredSizes(const std::string& ext, const std::string& path) {
  if (ext == ".stl") checkStl(path);
  else if (ext == ".ply") checkPlyKeywords(path), checkPly(path);
  else if (ext == ".vtk") checkLegacyVtk(path);
  else if (ext == ".obj") checkObj(path);
  else if (ext == ".vtp") checkVtp(path);
}

/// Cells must refer to existing points: later filters and rendering trust them.
void checkCells(vtkPolyData* mesh, const std::string& path) {
  const vtkIdType np = mesh->GetNumberOfPoints();
  for (vtkCellArray* cells : {mesh->GetVerts(), mesh->GetLines(), mesh->GetPolys(), mesh->GetStrips()}) {
    if (!cells) continue;
    vtkDataArray* conn = cells->GetConnectivityArray();
    for (vtkIdType i = 0; conn && i < conn->GetNumberOfValues(); ++i) {
      const double id = conn->GetComponent(i, 0);
      if (id < 0 || id >= np) throw IOError(path, "a cell refers to point " + std::to_string(vtkIdType(id)) +
                                                      " but the mesh has " + std::to_string(np) + " points");
    }
  }
}

void checkMesh(vtkPolyData* mesh, const std::string& path) {
  if (!mesh || !mesh->GetPoints() || mesh->GetNumberOfPoints() == 0) throw IOError(path, "mesh has no points");
  if (mesh->GetNumberOfCells() == 0) throw IOError(path, "mesh has no cells (only " + std::to_string(mesh->GetNumberOfPoints()) + " loose points)");
  vtkDataArray* pts = mesh->GetPoints()->GetData();
  for (vtkIdType i = 0; i < pts->GetNumberOfTuples(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(pts->GetComponent(i, c)))
        throw IOError(path, "mesh point " + std::to_string(i) + " has a NaN or infinite coordinate");
  checkCells(mesh, path);
}

void negateXY(vtkDataArray* a) {
  if (!a || a->GetNumberOfComponents() != 3) return;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    a->SetComponent(i, 0, -a->GetComponent(i, 0));
    a->SetComponent(i, 1, -a->GetComponent(i, 1));
  }
  a->Modified();
}

/// Slicer marks RAS files with "SPACE=RAS" in the header or a comment.
bool markedRAS(const std::string& path) {
  return detail::readPrefix(path, 4096).find("SPACE=RAS") != std::string::npos;
}

void rasToLps(vtkPolyData* mesh) {
  negateXY(mesh->GetPoints()->GetData());
  negateXY(mesh->GetPointData()->GetNormals());
  negateXY(mesh->GetCellData()->GetNormals());
  mesh->Modified();
}

std::string stem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  const std::string ext = fs::path(path).extension().string();
  return name.substr(0, name.size() - ext.size());
}

// --- writers ---------------------------------------------------------------

template <class W> void runWriter(W* w, const std::string& path) {
  detail::VtkErrorCapture capture;
  capture.watch(w);
  const int ok = w->Write();
  if (!ok || capture.hasError() || w->GetErrorCode() != vtkErrorCode::NoError)
    throw IOError(path, "cannot write mesh: " + (capture.hasError() ? capture.firstError() : std::string("writer failed")));
}

vtkSmartPointer<vtkPolyData> triangulated(vtkPolyData* mesh) {
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(mesh);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  return tri->GetOutput();
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void writeObjCells(std::ostream& out, vtkCellArray* cells, const char* tag, bool normals, bool tcoords) {
  const vtkIdType* ids = nullptr;
  vtkIdType n = 0;
  for (cells->InitTraversal(); cells->GetNextCell(n, ids);) {
    out << tag;
    for (vtkIdType k = 0; k < n; ++k) {
      const vtkIdType v = ids[k] + 1;
      out << ' ' << v;
      if (normals || tcoords) out << '/' << (tcoords ? std::to_string(v) : std::string()) << (normals ? "/" + std::to_string(v) : "");
    }
    out << '\n';
  }
}

/// Own OBJ writer: VTK's cannot add the SPACE=LPS comment.
void writeObj(vtkPolyData* mesh, const std::string& file, const std::string& path) {
  std::ofstream out(file);
  out << "# Hepatica mesh\n# SPACE=LPS\n";
  vtkDataArray* normals = mesh->GetPointData()->GetNormals();
  vtkDataArray* tc = mesh->GetPointData()->GetTCoords();
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) {
    const double* p = mesh->GetPoint(i);
    out << "v " << num(p[0]) << ' ' << num(p[1]) << ' ' << num(p[2]) << '\n';
  }
  for (vtkIdType i = 0; normals && i < normals->GetNumberOfTuples(); ++i)
    out << "vn " << num(normals->GetComponent(i, 0)) << ' ' << num(normals->GetComponent(i, 1)) << ' ' << num(normals->GetComponent(i, 2)) << '\n';
  for (vtkIdType i = 0; tc && i < tc->GetNumberOfTuples(); ++i)
    out << "vt " << num(tc->GetComponent(i, 0)) << ' ' << num(tc->GetNumberOfComponents() > 1 ? tc->GetComponent(i, 1) : 0) << '\n';
  writeObjCells(out, mesh->GetPolys(), "f", normals, tc);
  writeObjCells(out, mesh->GetLines(), "l", false, false);
  out.close();
  if (!out) throw IOError(path, "write failed (disk full or no permission?)");
}

void writeMeshFile(vtkPolyData* mesh, const std::string& ext, const std::string& file, const std::string& path, bool compress) {
  if (ext == ".vtk") {
    auto w = vtkSmartPointer<vtkPolyDataWriter>::New();
    w->SetInputData(mesh), w->SetFileName(file.c_str()), w->SetFileTypeToBinary();
    w->SetHeader("Hepatica output. SPACE=LPS");
    runWriter(w.GetPointer(), path);
  } else if (ext == ".vtp") {
    auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    w->SetInputData(mesh), w->SetFileName(file.c_str()), w->SetDataModeToBinary();
    // zlib level 1: a 180k-vertex liver is written 2.5x faster than at the
    // default level 5, the file is 1 % larger.
    if (compress) w->SetCompressionLevel(1);
    else w->SetCompressorTypeToNone();
    runWriter(w.GetPointer(), path);
  } else if (ext == ".stl") {
    auto w = vtkSmartPointer<vtkSTLWriter>::New();
    w->SetInputData(triangulated(mesh)), w->SetFileName(file.c_str()), w->SetFileTypeToBinary();
    w->SetHeader("SPACE=LPS");
    runWriter(w.GetPointer(), path);
  } else if (ext == ".ply") {
    auto w = vtkSmartPointer<vtkPLYWriter>::New();
    w->SetInputData(mesh), w->SetFileName(file.c_str()), w->SetFileTypeToBinary();
    w->AddComment("SPACE=LPS");
    runWriter(w.GetPointer(), path);
  } else if (ext == ".obj") {
    writeObj(mesh, file, path);
  } else {
    throw IOError(path, "unsupported mesh extension '" + ext + "' (" + supportedText() + ")");
  }
}

} // namespace

namespace detail {
vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path) {
  requireReadableFile(path);
  const std::string ext = fullExtension(path);
  if (std::find(modelExtensions().begin(), modelExtensions().end(), ext) != modelExtensions().end())
    checkDeclaredSizes(ext, path);
  vtkSmartPointer<vtkAlgorithm> reader = makeReader(ext, path);
  vtkSmartPointer<vtkPolyData> mesh = asPolyData(runReader(reader, path), path);
  checkMesh(mesh, path);
  if (markedRAS(path)) rasToLps(mesh);
  return mesh;
}
} // namespace detail

vtkSmartPointer<ModelNode> readModel(const std::string& path) {
  auto node = vtkSmartPointer<ModelNode>::New();
  node->setPolyData(detail::readPolyData(path));
  node->setName(stem(path));
  return node;
}

void writeModel(const ModelNode& model, const std::string& path, const WriteOptions& options) {
  const std::string ext = detail::fullExtension(path);
  if (std::find(modelExtensions().begin(), modelExtensions().end(), ext) == modelExtensions().end())
    throw IOError(path, "unsupported mesh extension '" + ext + "' (" + supportedText() + ")");
  vtkPolyData* mesh = model.polyData();
  if (!mesh || mesh->GetNumberOfPoints() == 0) throw IOError(path, "model '" + model.name() + "' has no points");
  detail::AtomicWrite w(path, options);
  writeMeshFile(mesh, ext, w.tempPath(), path, options.compress);
  w.commit();
}

} // namespace hepatica::io

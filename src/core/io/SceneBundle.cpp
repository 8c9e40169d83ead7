#include "io/SceneBundle.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkPointData.h>
#include <zip.h>

#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/NodeFactory.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace hepatica::io {

namespace {

constexpr const char* kSceneFile = "scene.json";
constexpr const char* kFormatName = "hepatica-scene";
constexpr std::uint64_t kMaxUnzippedBytes = std::uint64_t(32) << 30;

bool isZipPath(const std::string& path) {
  const std::string ext = detail::fullExtension(path);
  return ext == ".zip" || ext == ".hepatica";
}

/// Removes a folder tree when it goes out of scope (temporary work folders).
struct TempDir {
  fs::path path;
  explicit TempDir(fs::path p) : path(std::move(p)) {}
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// --- saving -------------------------------------------------------------------

std::string dataExtension(const Node& n) {
  if (VolumeNode::SafeDownCast(const_cast<Node*>(&n))) return ".nrrd";
  if (SegmentationNode::SafeDownCast(const_cast<Node*>(&n))) return ".seg.nrrd";
  if (ModelNode::SafeDownCast(const_cast<Node*>(&n))) return ".vtp";
  if (MarkupsNode::SafeDownCast(const_cast<Node*>(&n))) return ".mrk.json";
  return {};
}

/// Whether a data node has anything to write (empty nodes only live in scene.json).
bool hasData(Node& n) {
  if (auto* v = VolumeNode::SafeDownCast(&n)) return v->imageData() && v->imageData()->GetPointData()->GetScalars();
  if (auto* s = SegmentationNode::SafeDownCast(&n)) return s->hasGrid();
  if (auto* m = ModelNode::SafeDownCast(&n)) return m->polyData() && m->polyData()->GetNumberOfPoints() > 0;
  return MarkupsNode::SafeDownCast(&n) != nullptr;
}

std::string safeFileName(const std::string& id, const std::string& ext, std::set<std::string>& used) {
  std::string base;
  for (unsigned char c : id) base += (std::isalnum(c) || c == '_' || c == '-') ? char(c) : '_';
  if (base.empty()) base = "node";
  std::string name = base + ext;
  for (int i = 1; used.count(name); ++i) name = base + "_" + std::to_string(i) + ext;
  used.insert(name);
  return name;
}

void writeData(Node& n, const std::string& file) {
  if (auto* v = VolumeNode::SafeDownCast(&n)) return writeVolume(*v, file);
  if (auto* s = SegmentationNode::SafeDownCast(&n)) return writeSegmentation(*s, file);
  if (auto* m = ModelNode::SafeDownCast(&n)) return writeModel(*m, file);
  if (auto* k = MarkupsNode::SafeDownCast(&n)) return writeMarkups(std::vector<MarkupsNode*>{k}, file);
}

void writeSceneFolder(const Scene& scene, const fs::path& dir, Progress& progress) {
  json root;
  root["format"] = kFormatName;
  root["version"] = kSceneFormatVersion;
  root["layout"] = scene.layout();
  json nodes = json::array();
  std::set<std::string> used{kSceneFile};
  const auto all = scene.nodes();
  for (size_t i = 0; i < all.size(); ++i) {
    Node* n = all[i];
    progress.report(double(i) / double(all.size() + 1), "Saving " + n->name());
    json entry;
    n->writeProperties(entry["properties"]);
    const std::string ext = dataExtension(*n);
    if (!ext.empty() && hasData(*n)) {
      entry["dataFile"] = safeFileName(n->id(), ext, used);
      writeData(*n, (dir / entry["dataFile"].get<std::string>()).string());
    }
    nodes.push_back(entry);
  }
  root["nodes"] = nodes;
  std::ofstream out(dir / kSceneFile);
  out << root.dump(2) << "\n";
  out.close();
  if (!out) throw IOError((dir / kSceneFile).string(), "write failed");
}

void zipFolder(const fs::path& dir, const std::string& zipPath, const std::string& errPath) {
  int err = 0;
  zip_t* z = zip_open(zipPath.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) throw IOError(errPath, "cannot create zip file (libzip error " + std::to_string(err) + ")");
  for (auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    zip_source_t* src = zip_source_file(z, entry.path().c_str(), 0, -1);
    if (!src || zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE) < 0) {
      if (src) zip_source_free(src);
      const std::string msg = zip_strerror(z);
      zip_discard(z);
      throw IOError(errPath, "cannot add " + name + " to zip: " + msg);
    }
  }
  if (zip_close(z) != 0) {
    const std::string msg = zip_strerror(z);
    zip_discard(z);
    throw IOError(errPath, "cannot write zip: " + msg);
  }
}

/// Swaps a finished folder into place; an existing one must be a bundle.
void replaceFolder(const fs::path& fresh, const fs::path& target) {
  std::error_code ec;
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec) || !fs::exists(target / kSceneFile, ec))
      throw IOError(target.string(), "exists and is not a scene folder; refusing to replace it");
    const fs::path old = target.parent_path() / (".hepatica-old-" + detail::uniqueToken());
    fs::rename(target, old, ec);
    if (ec) throw IOError(target.string(), "cannot replace existing scene folder: " + ec.message());
    fs::rename(fresh, target, ec);
    if (ec) {
      fs::rename(old, target, ec);
      throw IOError(target.string(), "cannot move saved scene into place");
    }
    fs::remove_all(old, ec);
    return;
  }
  fs::rename(fresh, target, ec);
  if (ec) throw IOError(target.string(), "cannot move saved scene into place: " + ec.message());
}

// --- loading ------------------------------------------------------------------

void extractZip(const std::string& zipPath, const fs::path& dir) {
  int err = 0;
  zip_t* z = zip_open(zipPath.c_str(), ZIP_RDONLY, &err);
  if (!z) throw IOError(zipPath, "not a readable zip file (libzip error " + std::to_string(err) + ")");
  std::uint64_t total = 0;
  auto fail = [&](const std::string& reason) {
    zip_discard(z);
    throw IOError(zipPath, reason);
  };
  const zip_int64_t n = zip_get_num_entries(z, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    if (zip_stat_index(z, zip_uint64_t(i), 0, &st) != 0 || !st.name) fail("corrupt zip directory");
    const std::string name = st.name;
    // Bundles are flat; anything else could escape the extraction folder.
    if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name == "." || name == "..")
      fail("unexpected entry '" + name + "' in scene zip");
    total += st.size;
    if (total > kMaxUnzippedBytes) fail("zip content too large");
    zip_file_t* f = zip_fopen_index(z, zip_uint64_t(i), 0);
    if (!f) fail("cannot read entry " + name + ": " + zip_strerror(z));
    std::ofstream out(dir / name, std::ios::binary);
    char buf[1 << 16];
    zip_int64_t got;
    while ((got = zip_fread(f, buf, sizeof(buf))) > 0) out.write(buf, got);
    zip_fclose(f);
    if (got < 0 || !out) fail("cannot extract entry " + name);
  }
  zip_discard(z);
}

json readSceneJson(const fs::path& dir) {
  const fs::path file = dir / kSceneFile;
  std::ifstream in(file);
  if (!in) throw IOError(file.string(), "file not found (not a scene bundle)");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw IOError(file.string(), std::string("invalid JSON: ") + e.what());
  }
  if (!root.is_object() || root.value("format", std::string()) != kFormatName || !root.contains("nodes") || !root["nodes"].is_array())
    throw IOError(file.string(), "not a Hepatica scene file");
  if (root.value("version", 0) > kSceneFormatVersion)
    throw IOError(file.string(), "scene format version " + std::to_string(root.value("version", 0)) +
                                     " is newer than this program supports (" + std::to_string(kSceneFormatVersion) + ")");
  return root;
}

/// Reads a node's data file into `node` (before readProperties, which then
/// restores what the file cannot hold, e.g. segment tags, labelCounter).
void readData(Node& node, const fs::path& file) {
  const std::string f = file.string();
  if (auto* v = VolumeNode::SafeDownCast(&node)) {
    auto read = readVolume(f);
    v->setImageData(read->imageData(), read->geometry());
  } else if (auto* s = SegmentationNode::SafeDownCast(&node)) {
    s->copyFrom(*readSegmentation(f));
  } else if (auto* m = ModelNode::SafeDownCast(&node)) {
    m->setPolyData(readModel(f)->polyData());
  } else if (auto* k = MarkupsNode::SafeDownCast(&node)) {
    auto read = readMarkups(f);
    if (read.size() != 1) throw IOError(f, "expected exactly one markup in a scene data file");
    k->copyFrom(*read.front());
  } else {
    throw IOError(f, "node kind " + node.kind() + " has no data file");
  }
}

vtkSmartPointer<Node> loadNode(const json& entry, const fs::path& dir, const std::string& sceneFile) {
  if (!entry.is_object() || !entry.contains("properties") || !entry["properties"].is_object())
    throw IOError(sceneFile, "node entry without properties");
  const json& props = entry["properties"];
  const std::string kind = props.value("kind", std::string());
  vtkSmartPointer<Node> node = createNodeOfKind(kind);
  if (!node) throw IOError(sceneFile, "unknown node kind '" + kind + "'");
  const std::string id = props.value("id", std::string());
  if (id.empty()) throw IOError(sceneFile, "node without ID");
  node->setID(id);
  if (entry.contains("dataFile")) {
    const std::string name = entry["dataFile"].get<std::string>();
    if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name == "..")
      throw IOError(sceneFile, "invalid data file name '" + name + "'");
    readData(*node, dir / name);
  }
  node->readProperties(props);
  return node;
}

/// Loads every node into `temp`; returns the saved layout.
std::string loadInto(Scene& temp, const fs::path& dir, Progress& progress) {
  const json root = readSceneJson(dir);
  const std::string sceneFile = (dir / kSceneFile).string();
  std::vector<vtkSmartPointer<Node>> loaded;  // keeps nodes alive while moving them
  const json& entries = root["nodes"];
  for (size_t i = 0; i < entries.size(); ++i) {
    progress.report(double(i) / double(entries.size() + 1), "Loading node " + std::to_string(i + 1));
    vtkSmartPointer<Node> node = loadNode(entries[i], dir, sceneFile);
    if (temp.nodeByID(node->id())) throw IOError(sceneFile, "duplicate node ID '" + node->id() + "'");
    temp.addNode(node);
    loaded.push_back(node);
  }
  return root.value("layout", std::string("conventional"));
}

void loadFolder(Scene& target, const fs::path& dir, Progress& progress) {
  const std::string sceneFile = (dir / kSceneFile).string();
  vtkSmartPointer<Scene> temp = vtkSmartPointer<Scene>::New();
  try {
    temp->setLayout(loadInto(*temp, dir, progress));
  } catch (const json::exception& e) {
    throw IOError(sceneFile, std::string("invalid scene content: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw IOError(sceneFile, std::string("invalid scene content: ") + e.what());
  }
  // Success: swap everything in at once (one batch, IDs kept, undo cleared).
  target.takeContentFrom(*temp);
  progress.report(1.0, "Scene loaded");
}

} // namespace

void saveScene(const Scene& scene, const std::string& path, Progress& progress) {
  fs::path target = fs::absolute(path);
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(target.parent_path(), ec)) throw IOError(path, "folder does not exist: " + target.parent_path().string());
  TempDir work(target.parent_path() / (".hepatica-tmp-" + detail::uniqueToken()));
  if (!fs::create_directory(work.path, ec)) throw IOError(path, "cannot create temporary folder: " + ec.message());
  try {
    writeSceneFolder(scene, work.path, progress);
  } catch (const IOError& e) {
    throw IOError(path, "cannot save " + e.reason + " (" + fs::path(e.path).filename().string() + ")");
  }
  if (isZipPath(path)) {
    const std::string tempZip = (target.parent_path() / (".hepatica-tmp-" + detail::uniqueToken() + ".zip")).string();
    try {
      zipFolder(work.path, tempZip, path);
    } catch (...) {
      fs::remove(tempZip, ec);
      throw;
    }
    fs::rename(tempZip, target, ec);
    if (ec) {
      fs::remove(tempZip, ec);
      throw IOError(path, "cannot move saved scene into place");
    }
  } else {
    replaceFolder(work.path, target);
  }
  progress.report(1.0, "Scene saved");
}

void loadScene(Scene& scene, const std::string& path, Progress& progress) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path, "file not found");
  if (isZipPath(path) && !fs::is_directory(path, ec)) {
    TempDir work(fs::temp_directory_path() / ("hepatica-scene-" + detail::uniqueToken()));
    fs::create_directories(work.path, ec);
    extractZip(path, work.path);
    try {
      loadFolder(scene, work.path, progress);
    } catch (const IOError& e) {
      // Name the bundle the user opened, not the temporary extraction folder.
      throw IOError(path, fs::path(e.path).filename().string() + ": " + e.reason);
    }
    return;
  }
  if (!fs::is_directory(path, ec)) throw IOError(path, "not a scene folder or .zip/.hepatica file");
  loadFolder(scene, path, progress);
}

} // namespace hepatica::io

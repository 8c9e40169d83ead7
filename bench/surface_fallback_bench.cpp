// Which liver meshes the repair's session-8 fallbacks (voxel rebuild of
// surfaces folded through themselves, cutting short handles) make
// preparable, how far each rebuilt or cut surface is from its input, and
// that every mesh the old path prepared comes out identical (docs/surface.md
// "Session 8: volumetric rebuild and handles").
//
//   surface_fallback_bench --shared ../shared/data --out shared.csv
//       the 23 liver meshes of ../shared/data (9 + the 14 3D-IRCADb) through prepareSurface (12k
//       vertices), without and with the fallbacks, each prepared surface
//       mapped conformally (flipped triangles)
//   surface_fallback_bench --tsmcn DIR --out tsmcn.csv [--only NAME,...]
//       DIR holds all_obj/ (every tsmcn OBJ: the 14 3D-IRCADb and the 108
//       LiTS ones), edges/ and seg/ (the tarballs unpacked); each liver
//       through prepareLabelledLiver as the projection study runs it
//       (6000 vertices, retries), repairFallbacks off and on
//   [--closing MM] [--max-loop MM]   (--shared only: the rebuild's closing, the handle-loop limit)
//   [--skip-old]                     (only the new path)
//   [--save DIR]                     (--shared: each new-path surface as DIR/<name>.vtp)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "io/ModelIO.h"
#include "mapping/MapQuality.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/TriMesh.h"
#include "mesh/SurfacePreparation.h"
#include "resection/LabelledLiverPreparation.h"
#include "scene/ModelNode.h"

using namespace hepatica;
namespace fs = std::filesystem;

namespace {

double gClosing = 0;    // --closing MM: the rebuild's morphological closing (new path)
double gMaxLoop = -1;   // --max-loop MM: the handle-loop limit (new path; -1 = the default)
std::string gSave;      // --save DIR: the new path's prepared surfaces, for looking at them without re-preparing

const char* kSharedLivers[] = {
    "sofa-liver/liver.obj", "sofa-liver/liver2.obj", "sofa-liver/liver-smooth.obj", "sofa-liver/liver-smoothUV.obj",
    "sofa-liver/liver.vtk", "sksurgery-liver/liver_2002v.ply", "sksurgery-liver/overlay_case1b/liver_sub.ply",
    "sksurgery-liver/patient_liver_models/liver.vtk", "p2ilf-sample/meshGT.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-2.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-4.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-5.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-6.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-8.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-9.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-10.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-11.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-12.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-14.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-16.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj",
    "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-19.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-20.obj"};

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Exactly the same points (bitwise equal doubles) and triangles.
bool identical(vtkPolyData* a, vtkPolyData* b) {
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints() || a->GetNumberOfPolys() != b->GetNumberOfPolys()) return false;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    a->GetPoint(i, p), b->GetPoint(i, q);
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) return false;
  }
  const TriangleSoup s = soupFromPolyData(a), t = soupFromPolyData(b);
  return s.triangles == t.triangles;
}

std::string csvQuoted(std::string s) {
  for (char& c : s)
    if (c == '"' || c == '\n') c = '\'';
  return "\"" + s + "\"";
}

std::string loops(const MeshRepairReport& r) {
  std::ostringstream o;
  for (size_t i = 0; i < r.handleLoopLengths.size(); ++i) o << (i ? ";" : "") << r.handleLoopLengths[i];
  return o.str();
}

struct Outcome {
  bool ok = false;
  std::string why;
  vtkSmartPointer<vtkPolyData> surface;
  MeshRepairReport repair;
  double seconds = 0;
  int flips = -1, attempts = 0;
};

std::string row(const Outcome& o) {
  const MeshRepairReport& r = o.repair;
  std::ostringstream s;
  s << (o.ok ? "prepared" : "refused") << "," << r.volumetricRebuild << "," << r.handleLoopLengths.size() << ","
    << loops(r) << "," << r.refusedHandleLoopLength << "," << r.areaLossOfCut << "," << r.voxelSize << ","
    << r.volumeBeforeRebuild << "," << r.volume << "," << r.distanceToInput.meanAtoB << ","
    << r.distanceToInput.maxAtoB << "," << r.distanceToInput.meanBtoA << "," << r.distanceToInput.maxBtoA << ","
    << o.flips << "," << o.attempts << "," << o.seconds << "," << csvQuoted(o.why);
  return s.str();
}

const char* kColumns = "status,rebuilt,handles_cut,loops_mm,refused_loop_mm,area_loss_of_cut,voxel_mm,volume_before,"
                       "volume_after,mean_out_to_in,max_out_to_in,mean_in_to_out,max_in_to_out,flips,attempts,seconds,why";

Outcome prepareShared(vtkPolyData* input, bool fallbacks) {
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  SurfacePreparationOptions options;
  options.repairOptions.volumetricFallback = options.repairOptions.cutHandles = fallbacks;
  options.repairOptions.voxels.closingRadius = gClosing;
  if (gMaxLoop >= 0) options.repairOptions.maxHandleLoopLength = gMaxLoop;
  try {
    SurfacePreparationResult r = prepareSurface(input, options);
    o.ok = true, o.surface = r.mesh, o.repair = r.repair;
    SphericalConformalOptions m;
    m.requireBijective = false;
    const TriMesh mesh = fromPolyData(r.mesh);
    o.flips = evaluateMap(mesh, sphericalConformalMap(mesh, m).sphere).flippedTriangles;
  } catch (const MeshRepairRefused& e) {
    o.why = e.what(), o.repair = e.report;
  } catch (const std::exception& e) {
    o.why = e.what();
  }
  o.seconds = since(start);
  return o;
}

Outcome prepareTsmcn(const fs::path& dir, const std::string& name, bool fallbacks) {
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  LabelledLiverOptions options;
  options.repairFallbacks = fallbacks;
  const std::string obj = (dir / "all_obj" / (name + ".obj")).string();
  try {
    // The repair report is not kept by prepareLabelledLiver: repeat the repair (cheap) for it.
    SurfacePreparationOptions prep;
    prep.remesh = false;
    prep.repairOptions.volumetricFallback = prep.repairOptions.cutHandles = fallbacks;
    auto model = io::readModel(obj);
    try {
      o.repair = prepareSurface(model->polyData(), prep).repair;
    } catch (const MeshRepairRefused& e) {
      o.repair = e.report;
    } catch (const std::exception&) {
    }
    const LabelledLiver l = prepareLabelledLiver(obj, (dir / "edges" / (name + ".edges")).string(),
                                                 (dir / "seg" / (name + ".eseg")).string(),
                                                 {{2, "ligament"}, {3, "ridge"}}, options);
    o.ok = true, o.surface = l.surface, o.attempts = l.attempts, o.flips = 0;
  } catch (const std::exception& e) {
    o.why = e.what();
  }
  o.seconds = since(start);
  return o;
}

void compare(std::ofstream& csv, const std::string& name, const Outcome& old, const Outcome& now) {
  const std::string same = old.ok && now.ok ? (identical(old.surface, now.surface) ? "identical" : "DIFFERENT") : "";
  csv << csvQuoted(name) << "," << same << "," << row(old) << "," << row(now) << "\n";
  csv.flush();
  std::printf("%-40s old %-8s new %-8s %s rebuilt %d handles %zu loops %s flips %d out->in mean %.2f max %.2f  %.1f s  %s\n",
              name.c_str(), old.ok ? "prepared" : "refused", now.ok ? "prepared" : "refused", same.c_str(),
              int(now.repair.volumetricRebuild), now.repair.handleLoopLengths.size(), loops(now.repair).c_str(),
              now.flips, now.repair.distanceToInput.meanAtoB, now.repair.distanceToInput.maxAtoB, now.seconds,
              now.ok ? "" : now.why.substr(0, 160).c_str());
  std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
  std::string shared, tsmcn, out = "surface_fallback.csv";
  std::set<std::string> only;
  bool skipOld = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--shared") shared = value();
    else if (a == "--tsmcn") tsmcn = value();
    else if (a == "--out") out = value();
    else if (a == "--closing") gClosing = std::stod(value());
    else if (a == "--max-loop") gMaxLoop = std::stod(value());
    else if (a == "--only") {
      std::stringstream s(value());
      for (std::string n; std::getline(s, n, ',');) only.insert(n);
    } else if (a == "--skip-old") skipOld = true; // only the new path (the old one is then not compared)
    else if (a == "--save") gSave = value();
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::ofstream csv(out);
  csv << "mesh,old_vs_new";
  for (const char* side : {"old_", "new_"}) {
    std::stringstream s(kColumns);
    for (std::string c; std::getline(s, c, ',');) csv << "," << side << c;
  }
  csv << "\n";
  if (!shared.empty())
    for (const char* liver : kSharedLivers) {
      const fs::path path = fs::path(shared) / liver;
      if (!only.empty() && !only.count(liver)) continue;
      auto model = io::readModel(path.string());
      const Outcome old = skipOld ? Outcome{} : prepareShared(model->polyData(), false);
      const Outcome now = prepareShared(model->polyData(), true);
      compare(csv, liver, old, now);
      if (!gSave.empty() && now.ok) {
        fs::create_directories(gSave);
        auto node = vtkSmartPointer<ModelNode>::New();
        node->setPolyData(now.surface);
        io::writeModel(*node, (fs::path(gSave) / (path.stem().string() + ".vtp")).string());
      }
    }
  if (!tsmcn.empty()) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(fs::path(tsmcn) / "all_obj"))
      if (e.path().extension() == ".obj") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      if (!only.empty() && !only.count(name)) continue;
      if (!fs::exists(fs::path(tsmcn) / "edges" / (name + ".edges"))) continue;
      const Outcome old = skipOld ? Outcome{} : prepareTsmcn(tsmcn, name, false);
      compare(csv, name, old, prepareTsmcn(tsmcn, name, true));
    }
  }
  return 0;
}

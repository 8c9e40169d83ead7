// The steps of `hepatica-cli segment` outside the algorithms, one by one, on
// the files of a segment run: reading the CT (gzip NRRD), its float copy, the
// liver surface on the volume of interest, the segmentation node, writing the
// .seg.nrrd and the .vtp. Wall and CPU seconds per step, median of RUNS
// (docs/segmentation.md "Seventh round C"). DIR holds ct.nrrd, liver.seg.nrrd
// and report.json (the --report of `hepatica-cli segment`, for the VOI), e.g.
//   hepatica-cli phantom --size 512,512,200 --spacing 0.7,0.7,1.5 --seed 1 --noise 20 \
//     --output-ct DIR/ct.nrrd --output-label DIR/ref.seg.nrrd --seeds-out DIR/seeds.mrk.json
//   hepatica-cli segment --ct DIR/ct.nrrd --seeds DIR/seeds.mrk.json --output DIR/liver.seg.nrrd --report DIR/report.json
//   ./bin/segment_io_bench DIR [RUNS=5]
// Another build's library is measured with LD_LIBRARY_PATH=<its lib/> (the
// steps only use functions whose signatures did not change).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "BenchStats.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "mesh/LabelSurface.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

using namespace hepatica;
using Clock = std::chrono::steady_clock;

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Times {
  std::vector<double> wall, cpu;
};

void timed(std::map<std::string, Times>& out, const std::string& step, const std::function<void()>& fn) {
  const double c0 = cpuSeconds();
  const auto t0 = Clock::now();
  fn();
  out[step].wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  out[step].cpu.push_back(cpuSeconds() - c0);
}

Box voiOf(const std::string& reportPath) {
  std::ifstream in(reportPath);
  if (!in) throw std::runtime_error(reportPath + ": cannot read the segment report");
  const nlohmann::json j = nlohmann::json::parse(in);
  Box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = j.at("voi").at("lo").at(a), b.hi[a] = j.at("voi").at("hi").at(a);
  return b;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: segment_io_bench DIR [RUNS=5]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const Box voi = voiOf(dir + "/report.json");
  const std::string ordered[] = {"read CT", "float copy", "surface", "segmentation node", "write .seg.nrrd", "write .vtp"};
  std::map<std::string, Times> times;
  for (int r = 0; r < runs; ++r) {
    vtkSmartPointer<VolumeNode> ct;
    timed(times, "read CT", [&] { ct = io::readVolume(dir + "/ct.nrrd"); });
    timed(times, "float copy", [&] { volumeFromNode(*ct); });
    auto seg = io::readSegmentation(dir + "/liver.seg.nrrd");
    const Mask liver = maskFromImage(seg->layer(0), ct->geometry().spacing);
    ImageGeometry sub = ct->geometry();
    sub.origin = ct->geometry().indexToPhysical({double(voi.lo[0]), double(voi.lo[1]), double(voi.lo[2])});
    vtkSmartPointer<vtkPolyData> surface;
    timed(times, "surface", [&] { surface = surfaceFromMask(imageFromMask(crop(liver, voi)), sub); });
    vtkSmartPointer<SegmentationNode> node;
    timed(times, "segmentation node", [&] { node = liverSegmentationNode(*ct, liver); });
    timed(times, "write .seg.nrrd", [&] { io::writeSegmentation(*node, dir + "/bench-out.seg.nrrd"); });
    auto model = vtkSmartPointer<ModelNode>::New();
    model->setName("Liver");
    model->setPolyData(surface);
    timed(times, "write .vtp", [&] { io::writeModel(*model, dir + "/bench-out.vtp"); });
    std::printf("run %d:", r + 1);
    for (const auto& s : ordered) std::printf(" %s %.3f", s.c_str(), times[s].wall.back());
    std::printf(" (%lld surface points)\n", (long long)surface->GetNumberOfPoints());
  }
  std::printf("median of %d runs (wall / CPU s):", runs);
  for (const auto& s : ordered)
    std::printf(" %s %.3f / %.3f;", s.c_str(), bench::median(times[s].wall), bench::median(times[s].cpu));
  std::printf("\n");
  return 0;
}

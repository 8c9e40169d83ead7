// The only ITK translation unit of the segmentation (ITK templates compile slowly).
#include "segmentation/RegionGrowingBaseline.h"

#include <stdexcept>

#include <itkConfidenceConnectedImageFilter.h>
#include <itkImportImageFilter.h>

#include "segmentation/AnatomicalPostProcessing.h"

namespace hepatica {

namespace {
using FloatImage = itk::Image<float, 3>;
using LabelImage = itk::Image<unsigned char, 3>;

// Wraps the CT buffer (no copy; the Volume outlives the filter).
FloatImage::Pointer wrap(const Volume<float>& ct) {
  auto import = itk::ImportImageFilter<float, 3>::New();
  FloatImage::SizeType size = {{itk::SizeValueType(ct.nx), itk::SizeValueType(ct.ny), itk::SizeValueType(ct.nz)}};
  FloatImage::RegionType region;
  region.SetSize(size);
  import->SetRegion(region);
  const double spacing[3] = {ct.spacing[0], ct.spacing[1], ct.spacing[2]};
  import->SetSpacing(spacing);
  import->SetImportPointer(const_cast<float*>(ct.data.data()), ct.size(), false);
  import->Update();
  return import->GetOutput();
}
} // namespace

Mask regionGrowingBaseline(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                           const RegionGrowingParameters& p, int threads) {
  if (seeds.empty()) throw std::invalid_argument("no seeds");
  auto filter = itk::ConfidenceConnectedImageFilter<FloatImage, LabelImage>::New();
  filter->SetInput(wrap(ct));
  for (const auto& s : seeds) {
    if (!ct.contains(s[0], s[1], s[2])) throw std::invalid_argument("seed outside the volume");
    FloatImage::IndexType idx = {{s[0], s[1], s[2]}};
    filter->AddSeed(idx);
  }
  filter->SetMultiplier(p.multiplier);
  filter->SetNumberOfIterations(static_cast<unsigned int>(p.iterations));
  filter->SetInitialNeighborhoodRadius(static_cast<unsigned int>(p.initialRadius));
  filter->SetReplaceValue(1);
  filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(resolveThreads(threads)));
  filter->Update();
  Mask out(ct.nx, ct.ny, ct.nz, ct.spacing, 0);
  const unsigned char* r = filter->GetOutput()->GetBufferPointer();
  std::copy(r, r + out.size(), out.data.begin());
  if (p.fillHoles) parallelFor(0, out.nz, threads, [&](int z) { fillHolesSlice(out.slice(z), out.nx, out.ny); });
  if (p.largestComponent) keepLargestComponent(out);
  return out;
}

} // namespace hepatica

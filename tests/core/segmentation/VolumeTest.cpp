#include <gtest/gtest.h>
#include <vtkImageData.h>

#include "segmentation/MaskBox.h"
#include "segmentation/Volume.h"

using namespace hepatica;

TEST(SegVolume, CropPasteRoundTrip) {
  Volume<float> v(6, 5, 4);
  for (size_t i = 0; i < v.size(); ++i) v.data[i] = float(i);
  Box b{{1, 2, 1}, {4, 5, 3}};
  Volume<float> c = crop(v, b);
  ASSERT_EQ(c.nx, 3);
  EXPECT_EQ(c.at(0, 0, 0), v.at(1, 2, 1));
  EXPECT_EQ(c.at(2, 2, 1), v.at(3, 4, 2));
  Volume<float> w(6, 5, 4, {1, 1, 1}, -1.f);
  paste(c, b, w);
  EXPECT_EQ(w.at(3, 4, 2), v.at(3, 4, 2));
  EXPECT_EQ(w.at(0, 0, 0), -1.f);
}

TEST(SegVolume, ImageConversions) {
  Mask m(3, 2, 2, {0.5, 0.5, 2}, 0);
  m.at(1, 1, 1) = 1;
  auto img = imageFromMask(m);
  int d[3];
  img->GetDimensions(d);
  EXPECT_EQ(d[0] * d[1] * d[2], 12);
  Mask back = maskFromImage(img, m.spacing);
  EXPECT_EQ(back.data, m.data);
  EXPECT_EQ(countNonZero(back), 1u);
}

TEST(SegVolume, ParallelForCoversEveryIndexOnceAndRethrows) {
  std::vector<int> hit(101, 0);
  parallelFor(0, 101, 3, [&](int i) { hit[size_t(i)]++; });
  for (int h : hit) EXPECT_EQ(h, 1);
  EXPECT_THROW(parallelFor(0, 10, 2, [](int i) { if (i == 7) throw std::runtime_error("x"); }), std::runtime_error);
}

TEST(SegVolume, NonzeroBoxIsTheClampedGrownBoundingBox) {
  Mask m(8, 6, 5, {1, 1, 1}, 0);
  EXPECT_TRUE(nonzeroBox(m, 2).empty());
  m.at(2, 1, 3) = 1;
  m.at(5, 4, 1) = 7;  // any nonzero value
  Box b = nonzeroBox(m, 0);
  EXPECT_EQ(b.lo, (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(b.hi, (std::array<int, 3>{6, 5, 4}));
  b = nonzeroBox(m, 1);
  EXPECT_EQ(b.lo, (std::array<int, 3>{1, 0, 0}));
  EXPECT_EQ(b.hi, (std::array<int, 3>{7, 6, 5}));
  b = nonzeroBox(m, 10);  // clamped to the grid
  EXPECT_EQ(b.lo, (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(b.hi, (std::array<int, 3>{8, 6, 5}));
}

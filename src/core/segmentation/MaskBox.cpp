#include "segmentation/MaskBox.h"

#include <algorithm>

namespace hepatica {

Box nonzeroBox(const Mask& m, int margin) {
  Box b{{m.nx, m.ny, m.nz}, {0, 0, 0}};
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j) {
      const uint8_t* row = &m.at(0, j, k);
      const uint8_t* first = std::find_if(row, row + m.nx, [](uint8_t v) { return v != 0; });
      if (first == row + m.nx) continue;
      const uint8_t* last = std::find_if(std::make_reverse_iterator(row + m.nx), std::make_reverse_iterator(row),
                                         [](uint8_t v) { return v != 0; }).base();
      b.lo = {std::min(b.lo[0], int(first - row)), std::min(b.lo[1], j), std::min(b.lo[2], k)};
      b.hi = {std::max(b.hi[0], int(last - row)), std::max(b.hi[1], j + 1), k + 1};
    }
  if (b.empty()) return Box{};
  const int n[3] = {m.nx, m.ny, m.nz};
  for (int a = 0; a < 3; ++a) b.lo[a] = std::max(0, b.lo[a] - margin), b.hi[a] = std::min(n[a], b.hi[a] + margin);
  return b;
}

} // namespace hepatica

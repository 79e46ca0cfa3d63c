#include "model/plot/pixel_thinning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace foldhand::model::plot {

PixelGrid grid_over(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<size_t>& which, int nx, int ny) {
  PixelGrid g;
  g.nx = std::max(nx, 1);
  g.ny = std::max(ny, 1);
  g.x_min = g.y_min = INFINITY;
  g.x_max = g.y_max = -INFINITY;
  for (size_t i : which) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    g.x_min = std::min(g.x_min, x[i]);
    g.x_max = std::max(g.x_max, x[i]);
    g.y_min = std::min(g.y_min, y[i]);
    g.y_max = std::max(g.y_max, y[i]);
  }
  if (!(g.x_min <= g.x_max)) g.x_min = 0, g.x_max = 1, g.y_min = 0, g.y_max = 1;
  return g;
}

std::vector<size_t> thin_to_cells(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<size_t>& which, const PixelGrid& g) {
  const double wx = g.x_max - g.x_min, wy = g.y_max - g.y_min;
  std::vector<uint64_t> taken((static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny) + 63) / 64, 0);
  std::vector<size_t> kept;
  for (size_t k = which.size(); k-- > 0;) {  // backwards: the last point of a cell claims it
    const size_t i = which[k];
    const bool inside = std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= g.x_min &&
                        x[i] <= g.x_max && y[i] >= g.y_min && y[i] <= g.y_max;
    if (inside) {
      // A zero width puts every point in the first column (row).
      const int cx =
          wx > 0 ? std::min(g.nx - 1, static_cast<int>((x[i] - g.x_min) / wx * g.nx)) : 0;
      const int cy =
          wy > 0 ? std::min(g.ny - 1, static_cast<int>((y[i] - g.y_min) / wy * g.ny)) : 0;
      const size_t c =
          static_cast<size_t>(cy) * static_cast<size_t>(g.nx) + static_cast<size_t>(cx);
      const uint64_t bit = uint64_t{1} << (c % 64);
      if (taken[c / 64] & bit) continue;
      taken[c / 64] |= bit;
    }
    kept.push_back(i);
  }
  std::reverse(kept.begin(), kept.end());
  return kept;
}

}  // namespace foldhand::model::plot

// Scatter points thinned to one a pixel cell (model/plot/pixel_thinning.hpp). Oracle: the cells
// recomputed here with floor() for every input point — each occupied cell keeps exactly its last
// point, no cell keeps two, isolated outliers stay — on a million points of a noisy curve.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "model/plot/pixel_thinning.hpp"

using namespace foldhand::model::plot;

TEST(PixelThinning, OneLastPointPerOccupiedCellAndOutliersKept) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  const size_t n = 1000000;
  std::vector<double> x(n), y(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i % 20000) / 20000.0;  // 50 passes over the curve
    x[i] = 4095 * t;
    y[i] = 20 * t * t + noise(rng);
  }
  x[123456] = 2000, y[123456] = 45;  // spikes far from the curve
  x[777] = 100, y[777] = -30;
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  const PixelGrid g = grid_over(x, y, all, 300, 200);
  EXPECT_EQ(g.y_max, 45.0);
  EXPECT_EQ(g.y_min, -30.0);
  const std::vector<size_t> kept = thin_to_cells(x, y, all, g);
  auto cell = [&](size_t i) {
    const int cx = std::min(
        g.nx - 1, static_cast<int>(std::floor((x[i] - g.x_min) / (g.x_max - g.x_min) * g.nx)));
    const int cy = std::min(
        g.ny - 1, static_cast<int>(std::floor((y[i] - g.y_min) / (g.y_max - g.y_min) * g.ny)));
    return std::make_pair(cx, cy);
  };
  std::map<std::pair<int, int>, size_t> last;  // cell → its last point
  for (size_t i = 0; i < n; ++i) last[cell(i)] = i;
  ASSERT_EQ(kept.size(), last.size());
  EXPECT_LT(kept.size(), n / 20);  // it does thin
  for (size_t k = 0; k < kept.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(kept[k - 1], kept[k]);
    }
    EXPECT_EQ(last.at(cell(kept[k])), kept[k]);
  }
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), size_t{123456}));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), size_t{777}));
}

TEST(PixelThinning, KeepsWhatItCannotPlaceAndSparseSetsWhole) {
  const std::vector<double> x = {0, 1, 2, NAN, 3, 50}, y = {0, 1, 2, 1, INFINITY, 1};
  const std::vector<size_t> some = {0, 1, 2, 3, 4};
  const PixelGrid g = grid_over(x, y, some, 100, 100);  // over the finite of 0..4: [0, 2]²
  EXPECT_EQ(g.x_max, 2.0);
  // NaN, inf and the point outside the grid (index 5) are kept; 0, 1, 2 are in distinct cells.
  const std::vector<size_t> every = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(thin_to_cells(x, y, every, g), every);
  // A subset is thinned within itself, in its order.
  EXPECT_EQ(thin_to_cells(x, y, {2, 0}, g), (std::vector<size_t>{2, 0}));
  // All points equal: one cell, the last point.
  const std::vector<double> c(10, 5.0);
  const std::vector<size_t> ten = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_EQ(thin_to_cells(c, c, ten, grid_over(c, c, ten, 10, 10)), (std::vector<size_t>{9}));
}

#pragma once
// Points of a scatter plot thinned to one per pixel cell. A 10⁷-sample calibration log drew every
// sample into a 1100 × 900 PNG: gnuplot took 3.5 CPU-minutes and the data files 0.3 GB, for a
// picture in which all but one point of each pixel are hidden (issue 19, limits). Keeping one
// point of every occupied cell of a grid at least as fine as the plot's pixels gives the same
// picture at that resolution — outliers included, unlike keeping every k-th point. The last point
// of a cell is the one kept: gnuplot draws a series in file order, so it is the one on top (its
// colour, e.g. the load cycle, is what the full plot shows).
#include <cstddef>
#include <vector>

namespace foldhand::model::plot {

// Extent of the plotted data and the cell grid over it.
struct PixelGrid {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int nx = 1000, ny = 400;
};

// The nx × ny grid over the finite points (x[i], y[i]), i in `which`.
PixelGrid grid_over(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<size_t>& which, int nx, int ny);

// The members of `which` (in its order) that are the last of `which` in their cell of `grid`;
// points outside the grid or not finite are all kept (they are not this function's to hide).
std::vector<size_t> thin_to_cells(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<size_t>& which, const PixelGrid& grid);

}  // namespace foldhand::model::plot

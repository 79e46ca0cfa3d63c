#pragma once
// Per-step plot of in-hand rotation runs (Sec. III.C): the object's rotation and translation, the
// three contact normal forces and the compliant base angles against the palm's travel, one
// colour per run — what Fig. 8 shows of the experiment (forces through the stages), for the model.
#include <string>
#include <vector>

#include "model/inhand/inhand_simulation.hpp"

namespace foldhand::model::inhand {

struct InHandPlotSeries {
  std::string label;  // e.g. "65 mm, 11 g (lost past palm 0.038)"
  std::vector<InHandStep> steps;
  // Every sub-step held (InHandResult::path): drawn in the rotation and translation panels when
  // given, so a grasp lost between recorded steps still shows its motion.
  std::vector<InHandPathPoint> path;
};

// The label of a run for a legend: the sphere, and where the grasp was last held if it was lost
// (InHandResult::lost_past_palm_fraction).
std::string inhand_series_label(const InHandObject& object, bool completed,
                                double lost_past_palm_fraction);

// Writes a 2 × 2 PNG (io::render_png: atomic, throws std::runtime_error naming the file when
// gnuplot fails). Series without steps are left out; none at all throws std::invalid_argument.
void plot_inhand(const std::vector<InHandPlotSeries>& series, const std::string& png_path,
                 const std::string& title);

}  // namespace foldhand::model::inhand

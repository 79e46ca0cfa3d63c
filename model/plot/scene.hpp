#pragma once
// The plots' scene: layers (lines, filled polygons, points, arrows) in the hand frame b_h, with
// labels and legend keys, drawn by gnuplot in four panels. The three orthographic views plot two
// of the x y z columns; the perspective view plots the columns u v, a pinhole projection computed
// here (gnuplot's splot is orthographic). Internal to model/plot (hand_figure.cpp builds scenes).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/plot/hand_figure.hpp"

namespace foldhand::model::plot {

using Eigen::Vector3d;

enum View : unsigned { kTop = 1, kSide = 2, kFront = 4, kPersp = 8, kAll = 15 };

struct Layer {
  enum Kind { kLines, kFilled, kPoints, kVectors } kind = kLines;
  std::vector<std::vector<Vector3d>> lines;  // kLines/kFilled (one polygon)/kPoints (one list)
  std::vector<Arrow> arrows;                 // kVectors
  std::string style;                         // gnuplot `with …` clause
  unsigned views = kAll;
};

struct KeyEntry {
  std::string with;  // e.g. "lines lw 3 lc rgb '#e41a1c'"
  std::string title;
};

struct Label {
  Vector3d at_m;
  std::string text;
  std::string style;  // e.g. "font ',9' tc rgb '#333333'"
  unsigned views = kAll;
};

struct Scene {
  std::string title;
  std::vector<std::string> subtitle;  // lines under the title
  std::vector<Layer> layers;
  std::vector<KeyEntry> keys;
  std::vector<Label> labels;
  bool axis_triad = true;
};

// Draws `scene` into a PNG of width × height pixels (atomically; gnuplot via io::render_png).
void render_scene(const Scene& scene, const std::string& png_path, int width, int height);

}  // namespace foldhand::model::plot

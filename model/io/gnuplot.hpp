#pragma once
// PNG plots through gnuplot (the pngcairo terminal): data files and the script go to a private
// temporary directory, gnuplot draws into it, and the PNG is renamed into place only when gnuplot
// succeeded, so a failed plot never leaves a partial file.
#include <string>
#include <utility>
#include <vector>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

struct GnuplotData {
  std::string name;     // file name the script refers to, e.g. "thumb.dat"
  std::string content;  // whitespace-separated columns
};

// A gnuplot single-quoted string (titles, labels): only ' needs doubling.
std::string gnuplot_quote(const std::string& s);

// One plot: `script` must not set the terminal or output: they are prepended (pngcairo,
// width × height); it reads `data` by their names.
struct PngJob {
  std::string png_path;
  std::string script;
  std::vector<GnuplotData> data;
  int width = 1000, height = 750;
};

// Throws std::runtime_error naming `png_path` when gnuplot is missing or fails.
void render_png(const std::string& png_path, const std::string& script,
                const std::vector<GnuplotData>& data, int width = 1000, int height = 750);

// Every job in one gnuplot process, each in its own folder and from a fresh session (`reset
// session`): the PNGs are byte for byte render_png's, and gnuplot's start-up (≈ 55 ms of the
// ≈ 83 ms a small plot takes here) is paid once. Each PNG is renamed into place once drawn;
// gnuplot stops at a failing script, and the first job without its PNG is the one named.
void render_pngs(const std::vector<PngJob>& jobs);

}  // namespace foldhand::model::io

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

// `script` must not set the terminal or output: they are prepended (pngcairo, width × height).
// Throws std::runtime_error naming `png_path` when gnuplot is missing or fails.
void render_png(const std::string& png_path, const std::string& script,
                const std::vector<GnuplotData>& data, int width = 1000, int height = 750);

}  // namespace foldhand::model::io

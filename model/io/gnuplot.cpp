#include "model/io/gnuplot.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "model/io/atomic_file.hpp"

namespace foldhand::model::io {
namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q.append("'\\''");
    else
      q.push_back(c);
  }
  return q.append("'");
}
}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

void render_png(const std::string& png_path, const std::string& script,
                const std::vector<GnuplotData>& data, int width, int height) {
  namespace fs = std::filesystem;
  std::string tmpl = (fs::temp_directory_path() / "foldhand-plot-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr)
    throw std::runtime_error("cannot create a temporary directory");
  const fs::path dir(tmpl);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  for (const auto& d : data) write_file_atomic((dir / d.name).string(), d.content);
  std::string full = "set terminal pngcairo size " + std::to_string(width) + "," +
                     std::to_string(height) + " enhanced font 'Sans,10'\n";
  full.append("set output 'plot.png'\n").append(script).append("\nunset output\n");
  write_file_atomic((dir / "plot.gp").string(), full);
  const std::string cmd =
      "cd " + shell_quote(dir.string()) + " && gnuplot plot.gp > gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(dir / "plot.png")) {
    std::string log;
    try {
      log = read_file((dir / "gnuplot.log").string()).substr(0, 600);
    } catch (const std::exception&) {
    }
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
    throw std::runtime_error("plot '" + png_path +
                             "': gnuplot failed or is not installed (scripts/install-deps "
                             "installs gnuplot-nox)" +
                             (log.empty() ? std::string() : ": " + log));
  }
  // Same-filesystem rename when possible; otherwise copy to a temporary beside the target first.
  const std::string content = read_file((dir / "plot.png").string());
  write_file_atomic(png_path, content);
}

}  // namespace foldhand::model::io

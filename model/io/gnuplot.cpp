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
  render_pngs({PngJob{png_path, script, data, width, height}});
}

void render_pngs(const std::vector<PngJob>& jobs) {
  namespace fs = std::filesystem;
  if (jobs.empty()) return;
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
  std::string full;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const PngJob& job = jobs[k];
    const std::string sub = std::to_string(k);
    fs::create_directory(dir / sub);
    for (const auto& d : job.data) write_file_atomic((dir / sub / d.name).string(), d.content);
    full.append("reset session\ncd '" + sub + "'\n")
        .append("set terminal pngcairo size " + std::to_string(job.width) + "," +
                std::to_string(job.height) + " enhanced font 'Sans,10'\n")
        .append("set output 'plot.png'\n")
        .append(job.script)
        .append("\nunset output\ncd '..'\n");
  }
  write_file_atomic((dir / "plot.gp").string(), full);
  const std::string cmd =
      "cd " + shell_quote(dir.string()) + " && gnuplot plot.gp > gnuplot.log 2>&1";
  const bool ran = std::system(cmd.c_str()) == 0;
  // `set output` creates a job's file before its script runs, and gnuplot stops at the first
  // failing script: when it failed, the last job with a file is the failed one (its file may be
  // partial), and those before it were drawn whole.
  size_t started = 0;
  while (started < jobs.size() && fs::exists(dir / std::to_string(started) / "plot.png")) ++started;
  const size_t drawn = ran ? started : started > 0 ? started - 1 : 0;
  // Same-filesystem rename when possible; otherwise a temporary beside the target first.
  for (size_t k = 0; k < drawn; ++k)
    write_file_atomic(jobs[k].png_path, read_file((dir / std::to_string(k) / "plot.png").string()));
  if (drawn == jobs.size()) return;
  std::string log;
  try {
    log = read_file((dir / "gnuplot.log").string()).substr(0, 600);
  } catch (const std::exception&) {
  }
  while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
  throw std::runtime_error("plot '" + jobs[drawn].png_path +
                           "': gnuplot failed or is not installed (scripts/install-deps "
                           "installs gnuplot-nox)" +
                           (log.empty() ? std::string() : ": " + log));
}

}  // namespace foldhand::model::io

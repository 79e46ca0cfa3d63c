// io::render_pngs (model/io/gnuplot.hpp): plots drawn in one gnuplot process are byte for byte
// the ones render_png draws alone, and a failing script in the middle of a batch leaves the
// plots before it in place, nothing of its own or after it, and is the one the error names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/io/atomic_file.hpp"
#include "model/io/gnuplot.hpp"

namespace foldhand::model {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("foldhand-gnuplot-batch-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Three plots that leave different state behind (a label, an arrow, a log scale, a variable):
// each must be drawn as if alone.
std::vector<io::PngJob> jobs(const fs::path& d) {
  const std::string dat = "0 1\n1 4\n2 9\n3 16\n";
  return {
      {(d / "a.png").string(),
       "set label 'left behind' at 1, 5\nset logscale y\nk = 3\nplot 'p.dat' with lines",
       {{"p.dat", dat}},
       400,
       300},
      {(d / "b.png").string(),
       "set arrow from 0,0 to 2,8\nplot 'p.dat' using 1:2 with points",
       {{"p.dat", dat}},
       500,
       320},
      {(d / "c.png").string(),
       "plot 'q.dat' with linespoints",
       {{"q.dat", "0 0\n1 1\n"}},
       400,
       300},
  };
}

TEST(GnuplotBatch, PlotsAreTheSingleRendersByteForByte) {
  const fs::path alone = fresh_dir("alone"), batch = fresh_dir("batch");
  for (const io::PngJob& j : jobs(alone))
    io::render_png(j.png_path, j.script, j.data, j.width, j.height);
  io::render_pngs(jobs(batch));
  for (const char* name : {"a.png", "b.png", "c.png"}) {
    const std::string one = io::read_file((alone / name).string());
    ASSERT_GT(one.size(), 1000u) << name;
    EXPECT_EQ(one, io::read_file((batch / name).string())) << name;
  }
}

TEST(GnuplotBatch, AFailingScriptIsNamedAndLeavesNothingOfItsOwn) {
  const fs::path d = fresh_dir("failing");
  std::vector<io::PngJob> j = jobs(d);
  j[1].script = "plot 'no_such_file.dat' with lines";
  try {
    io::render_pngs(j);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "b.png").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_file"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(d / "a.png"));
  EXPECT_FALSE(fs::exists(d / "b.png"));
  EXPECT_FALSE(fs::exists(d / "c.png"));
  // The last job failing after everything before it was drawn.
  const fs::path d2 = fresh_dir("failing-last");
  std::vector<io::PngJob> k = jobs(d2);
  k[2].script = "plot 'no_such_file.dat' with lines";
  EXPECT_THROW(io::render_pngs(k), std::runtime_error);
  EXPECT_TRUE(fs::exists(d2 / "a.png"));
  EXPECT_TRUE(fs::exists(d2 / "b.png"));
  EXPECT_FALSE(fs::exists(d2 / "c.png"));
}

TEST(GnuplotBatch, NoJobsDoNothing) {
  EXPECT_NO_THROW(io::render_pngs({}));
}

}  // namespace
}  // namespace foldhand::model

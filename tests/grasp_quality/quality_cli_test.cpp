// `foldhand quality` end to end and the contact CSV reader's errors (file:line and column).
#include <gtest/gtest.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/grasp/contact_csv.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"

namespace foldhand::model::grasp {
namespace {

struct CliRun {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  // Per process: ctest runs tests of this file in parallel processes.
  const std::string path =
      ::testing::TempDir() + "/foldhand_quality_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

CliRun run_cli(const std::string& args) {
  const std::string tag = std::to_string(::getpid());
  const std::string out = ::testing::TempDir() + "/foldhand_quality_stdout_" + tag;
  const std::string err = ::testing::TempDir() + "/foldhand_quality_stderr_" + tag;
  const std::string cmd =
      std::string("'") + FOLDHAND_CLI + "' quality " + args + " >'" + out + "' 2>'" + err + "'";
  CliRun r;
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Three contacts 120° apart on a circle of radius 0.04 m, normals inward: SSV = r√(3/2),
// VM = 13.5 r³ (derived in grasp_matrix_test.cpp), force closure with μ = 0.5.
const char* kDisc =
    "# disc, r = 40 mm\n"
    "x_m,y_m,z_m,nx,ny,nz\n"
    "0.04,0,0,-2,0,0\n"  // normal length 2: normalised by the reader
    "-0.02,0.034641016151377546,0,0.5,-0.8660254037844386,0\n"
    "-0.02,-0.034641016151377546,0,0.5,0.8660254037844386,0\n";

TEST(QualityCli, JsonHasTheDocumentedKeysAndValues) {
  const std::string path = write_temp("disc.csv", kDisc);
  const CliRun r = run_cli("--contacts '" + path + "' --mu 0.5 --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"ssv", "vm", "isotropy", "epsilon", "force_closure", "contacts",
                          "center_m", "mu", "version", "contacts_sha256", "torque_length_m"})
    EXPECT_TRUE(j.contains(key)) << key;
  const double rad = 0.04;
  EXPECT_NEAR(j["ssv"].get<double>(), rad * std::sqrt(1.5), 1e-9);
  EXPECT_NEAR(j["vm"].get<double>(), 13.5 * rad * rad * rad, 1e-12);
  EXPECT_NEAR(j["isotropy"].get<double>(), rad * std::sqrt(1.5) / std::sqrt(3.0), 1e-9);
  EXPECT_TRUE(j["force_closure"].get<bool>());
  EXPECT_GT(j["epsilon"].get<double>(), 0.0);
  EXPECT_EQ(j["contacts"].get<int>(), 3);
  EXPECT_EQ(j["version"].get<std::string>(), kVersion);
  EXPECT_DOUBLE_EQ(j["mu"].get<double>(), 0.5);
  ASSERT_EQ(j["center_m"].size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["center_m"][i].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(j["torque_length_m"].get<double>(), 0.04, 1e-12);
}

TEST(QualityCli, FrictionlessAndGivenCentre) {
  const std::string path = write_temp("disc0.csv", kDisc);
  const CliRun r = run_cli("--contacts '" + path + "' --mu 0 --center 0,0,0.02 --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["force_closure"].get<bool>());  // three frictionless contacts cannot
  EXPECT_EQ(j["epsilon"].get<double>(), 0.0);
  EXPECT_NEAR(j["center_m"][2].get<double>(), 0.02, 1e-15);
  EXPECT_NEAR(j["vm"].get<double>(), 13.5 * 0.04 * 0.04 * 0.04, 1e-12);  // centre-independent
  EXPECT_EQ(r.err, "");
}

TEST(QualityCli, TextReport) {
  const std::string path = write_temp("disc_text.csv", kDisc);
  const CliRun r = run_cli("--contacts '" + path + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("SSV"), std::string::npos);
  EXPECT_NE(r.out.find("force closure   yes"), std::string::npos);
  EXPECT_NE(r.out.find("metres"), std::string::npos);
}

TEST(QualityCli, BadCsvExitsTwoNamingFileLineAndColumn) {
  const std::string path =
      write_temp("bad.csv", "x_m,y_m,z_m,nx,ny,nz\n0.01,0,0,-1,0,0\n0.02,abc,0,-1,0,0\n");
  const CliRun r = run_cli("--contacts '" + path + "' --json");
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(path + ":3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("y_m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column 2"), std::string::npos) << r.err;
}

TEST(QualityCli, MissingFileAndBadCentreExitTwo) {
  EXPECT_EQ(run_cli("--contacts /nonexistent/contacts.csv").rc, 2);
  const std::string path = write_temp("disc_c.csv", kDisc);
  const CliRun r = run_cli("--contacts '" + path + "' --center 1,2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--center"), std::string::npos) << r.err;
}

void expect_input_error(const std::string& text, int line, const std::string& key,
                        const std::string& fragment) {
  try {
    parse_contacts_csv(text, "c.csv");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.csv");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ContactCsv, ErrorsNameLineAndColumn) {
  expect_input_error("x,y,z,nx,ny,nz\n1,2,3,0,0,1\n", 1, "header", "x_m,y_m,z_m,nx,ny,nz");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n0,0,0,0,0,1\n0,0,0,0,0\n", 3, "", "got 5");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n\n# c\n0,0,0,0,0,nan\n", 4, "nz", "column 6");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n0,0,,0,0,1\n", 2, "z_m", "column 3");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n0.01,0,0,0,0,0\n", 2, "nx,ny,nz", "non-zero normal");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n1.5x,0,0,0,0,1\n", 2, "x_m", "'1.5x'");
  expect_input_error("x_m,y_m,z_m,nx,ny,nz\n", 1, "", "at least one contact");
  expect_input_error("", 1, "header", "no data");
}

TEST(ContactCsv, AcceptsCommentsSpacesCrlfAndNormalises) {
  const ContactSet cs = parse_contacts_csv(
      "# measured\r\n x_m , y_m,z_m,nx,ny,nz\r\n0.01, +2e-2 ,-0.003,0,3,4\r\n\r\n", "c.csv");
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].position_m, Eigen::Vector3d(0.01, 0.02, -0.003));
  EXPECT_NEAR((cs[0].normal - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace foldhand::model::grasp

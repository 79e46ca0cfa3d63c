// The two executables (cli/main.cpp): `foldhand` runs the commands that need neither MuJoCo nor
// Ceres' solver nor NLopt itself and hands every other first word to `foldhand-full`, which has
// every command. Both must behave as one program.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {

using foldhand::testing::run_cli;

const std::string kFull =
    (std::filesystem::path(FOLDHAND_CLI).parent_path() / "foldhand-full").string();

// The standard output of a shell command.
std::string output_of(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

std::string run_full(const std::string& args) {
  return output_of("'" + kFull + "' " + args + " 2>/dev/null");
}

std::string ldd(const std::string& exe) {
  return output_of("ldd '" + exe + "' 2>&1");
}

}  // namespace

TEST(CliDispatch, LightCommandsGiveTheFullExecutablesOutput) {
  for (const char* args : {"workspace --state compliant --samples 2048 --json", "hand show --json",
                           "palm --json", "table1 --samples 512 --json", "version"}) {
    const auto light = run_cli(args, false);
    ASSERT_EQ(light.status, 0) << args;
    EXPECT_FALSE(light.out.empty()) << args;
    EXPECT_EQ(light.out, run_full(args)) << args;
  }
}

TEST(CliDispatch, OtherWordsRunTheFullExecutable) {
  const auto help = run_cli("--help");
  EXPECT_EQ(help.status, 0);
  for (const char* cmd : {"study", "benchmark", "optimize", "inhand", "calibrate", "workspace"})
    EXPECT_NE(help.out.find(cmd), std::string::npos) << cmd;
  EXPECT_EQ(run_cli("calibrate --help").status, 0);
  const auto unknown = run_cli("nosuch");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.out.find("unknown command 'nosuch'"), std::string::npos) << unknown.out;
  const auto none = run_cli("");
  EXPECT_EQ(none.status, 2);
}

// What the split is for: the light executable does not load the heavy libraries (the full one
// does, so the check can fail), and neither loads Ipopt before a program is solved: only the
// module libfoldhand_ipopt.so beside them links it (model/solvers/jet_nlp.cpp loads it).
TEST(CliDispatch, LightExecutableLoadsNoHeavyLibrary) {
  const std::string light = ldd(FOLDHAND_CLI), full = ldd(kFull);
  for (const char* lib : {"libmujoco", "libnlopt", "libglog", "libcholmod"}) {
    EXPECT_EQ(light.find(lib), std::string::npos) << lib << " in\n" << light;
    EXPECT_NE(full.find(lib), std::string::npos) << lib << " not in\n" << full;
  }
  const std::string module =
      ldd((std::filesystem::path(FOLDHAND_CLI).parent_path() / "libfoldhand_ipopt.so").string());
  for (const char* lib : {"libipopt", "libdmumps"}) {
    EXPECT_EQ(light.find(lib), std::string::npos) << lib << " in\n" << light;
    EXPECT_EQ(full.find(lib), std::string::npos) << lib << " in\n" << full;
    EXPECT_NE(module.find(lib), std::string::npos) << lib << " not in\n" << module;
  }
}

// `foldhand springs …` end to end: JSON keys and values, text output, and bad options refused with
// exit code 2 and the option named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Run {
  int code;
  std::string out;
  std::string err;
};

Run run(const std::string& args) {
  // Per process: ctest runs tests of this file in parallel processes.
  const std::string err_path =
      ::testing::TempDir() + "springs_cli_stderr_" + std::to_string(::getpid()) + ".txt";
  const std::string cmd = std::string(FOLDHAND_CLI) + " " + args + " 2>" + err_path;
  Run r{};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "", "popen failed"};
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(err_path.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    std::fclose(f);
  }
  return r;
}

nlohmann::json json_of(const Run& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST(SpringsCli, TorsionAnalyseJson) {
  // Hand values in torsion_test: 6.000 ideal, 5.6588 Shigley, σ = 320.81 MPa at 18°.
  const auto j =
      json_of(run("springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --deflection-deg 18 --json"));
  EXPECT_NEAR(j.at("rate_nmm_per_rad").get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j.at("rate_shigley_nmm_per_rad").get<double>(), 5.6588, 1e-4);
  EXPECT_NEAR(j.at("stress_mpa").get<double>(), 320.81, 0.01);
  EXPECT_NEAR(j.at("wahl_ki").get<double>(), 1.069358, 1e-6);
  EXPECT_TRUE(j.at("within_allowable").get<bool>());
  EXPECT_EQ(j.at("mode"), "analyse");
  EXPECT_EQ(j.at("spring").at("material"), "music_wire");
  EXPECT_TRUE(j.contains("tool_version"));
  for (const char* k : {"stress_margin", "safety_factor", "allowable_mpa", "tensile_strength_mpa",
                        "max_deflection_deg", "wound_inner_diameter_mm", "moment_nmm"})
    EXPECT_TRUE(j.contains(k)) << k;
}

TEST(SpringsCli, TorsionPreloadAddsToDeflection) {
  const auto a =
      json_of(run("springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --deflection-deg 18 "
                  "--preload-deg 10 --json"));
  EXPECT_NEAR(a.at("deflection_deg").get<double>(), 28.0, 1e-9);
  // σ is linear in θ: 320.81·28/18 = 499.04 MPa.
  EXPECT_NEAR(a.at("stress_mpa").get<double>(), 499.04, 0.02);
}

TEST(SpringsCli, TorsionPalmSpringOverTheAllowableAtSixtyDegrees) {
  const auto j =
      json_of(run("springs torsion --wire-mm 0.7 --od-mm 4 --coils 3 --deflection-deg 60 --json"));
  EXPECT_NEAR(j.at("rate_nmm_per_rad").get<double>(), 78.442, 1e-3);
  EXPECT_FALSE(j.at("within_allowable").get<bool>());
  const auto r = run("springs torsion --wire-mm 0.7 --od-mm 4 --coils 3 --deflection-deg 60");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("OVER THE ALLOWABLE"), std::string::npos) << r.out;
}

TEST(SpringsCli, TorsionInversions) {
  auto j = json_of(run("springs torsion --wire-mm 0.4 --od-mm 5 --target-nmm-per-rad 6 --json"));
  EXPECT_EQ(j.at("mode"), "coils_for_rate");
  EXPECT_NEAR(j.at("spring").at("coils").get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j.at("rate_nmm_per_rad").get<double>(), 6.0, 1e-9);
  j = json_of(run("springs torsion --od-mm 5 --coils 3 --target-nmm-per-rad 6 --json"));
  EXPECT_EQ(j.at("mode"), "wire_for_rate");
  EXPECT_NEAR(j.at("spring").at("wire_mm").get<double>(), 0.4, 1e-8);
}

TEST(SpringsCli, TorsionTunerJson) {
  const auto j =
      json_of(run("springs torsion --target-nmm-per-rad 6 --max-od-mm 6 --max-coils 6 "
                  "--deflection-deg 18 --top 5 --json"));
  EXPECT_EQ(j.at("mode"), "tune");
  EXPECT_NEAR(j.at("target_nmm_per_rad").get<double>(), 6.0, 1e-12);
  const auto& ps = j.at("proposals");
  ASSERT_EQ(ps.size(), 5u);
  for (const auto& p : ps) {
    EXPECT_TRUE(p.contains("rate_nmm_per_rad"));
    EXPECT_TRUE(p.contains("rate_error_pct"));
    EXPECT_LE(p.at("spring").at("od_mm").get<double>(), 6.0 + 1e-9);
  }
  // 6.000 N·mm/rad is exactly the paper's 0.4 × 5 × 3 spring.
  EXPECT_NEAR(ps[0].at("spring").at("wire_mm").get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(ps[0].at("spring").at("od_mm").get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(ps[0].at("spring").at("coils").get<double>(), 3.0, 1e-12);
  EXPECT_GT(j.at("candidates_considered").get<int>(), 0);
}

TEST(SpringsCli, ExtensionAnalyseAndTuneJson) {
  // Hand value in extension_test: 0.932302 N/mm.
  auto j = json_of(
      run("springs extension --wire-mm 0.5 --od-mm 4.5 --coils 10 --extension-mm 5 --json"));
  EXPECT_NEAR(j.at("rate_n_per_mm").get<double>(), 0.932302, 1e-6);
  EXPECT_NEAR(j.at("force_n").get<double>(), 4.66151, 1e-5);
  EXPECT_EQ(j.at("governing"), "hook_bending");
  j =
      json_of(run("springs extension --target-n-per-mm 0.5 --max-od-mm 5 --max-coils 20 "
                  "--extension-mm 10 --json"));
  ASSERT_EQ(j.at("proposals").size(), 5u);
  for (const auto& p : j.at("proposals")) {
    EXPECT_NEAR(p.at("rate_n_per_mm").get<double>(), 0.5, 0.5 * 0.01);
    EXPECT_GE(p.at("stress_margin").get<double>(), 0);
  }
  j = json_of(run("springs extension --wire-mm 0.5 --od-mm 4.5 --target-n-per-mm 0.932302 --json"));
  EXPECT_NEAR(j.at("spring").at("coils").get<double>(), 10.0, 1e-4);
}

TEST(SpringsCli, TextOutputNamesTheRate) {
  const auto r = run("springs torsion --wire-mm 0.4 --od-mm 5 --coils 3");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 N·mm/rad"), std::string::npos) << r.out;
}

TEST(SpringsCli, BadOptionsAreRefusedNamingTheOption) {
  struct Case {
    const char* args;
    const char* names;
  };
  const Case cases[] = {
      {"springs torsion --wire-mm -0.4 --od-mm 5 --coils 3", "--wire-mm"},
      {"springs torsion --wire-mm 0.4 --od-mm 0.4 --coils 3", "--od-mm"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils 0", "--coils"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --material brass", "--material"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --rate-model magic", "--rate-model"},
      {"springs torsion --wire-mm 0.4 --od-mm 5", "--coils"},
      {"springs torsion --target-nmm-per-rad 6 --max-coils 6", "--max-od-mm"},
      {"springs torsion --target-nmm-per-rad -6 --max-od-mm 6 --max-coils 6",
       "--target-nmm-per-rad"},
      {"springs torsion --target-nmm-per-rad 6 --max-od-mm 0.3 --max-coils 6", "--max-od-mm"},
      {"springs torsion --target-nmm-per-rad 6 --max-od-mm 6 --max-coils 6 --top 0", "--top"},
      {"springs torsion --target-nmm-per-rad 6 --wire-mm 0.4 --od-mm 5 --coils 3",
       "--target-nmm-per-rad"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --arbor-mm -1", "--arbor-mm"},
      {"springs extension --wire-mm 0.5 --od-mm 0.3 --coils 10", "--od-mm"},
      {"springs extension --wire-mm 0.5 --od-mm 4.5 --coils 10 --extension-mm -1",
       "--extension-mm"},
      {"springs extension --target-n-per-mm 0.5 --max-od-mm 0.2 --max-coils 10", "--max-od-mm"},
      {"springs extension --target-n-per-mm 0 --max-od-mm 5 --max-coils 10", "--target-n-per-mm"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

// Springs that cannot be wound are refused before any number is printed (torsion.hpp,
// kMinSpringIndex): the 3 mm wire in a 5 mm OD has C = 2/3, whose Wahl factor
// (4C² − C − 1)/(4C(C − 1)) = −0.125 used to be printed with negative stress and deflection.
TEST(SpringsCli, UnwindableSpringsAreRefused) {
  struct Case {
    const char* args;
    const char* key;
    const char* says;
  };
  const Case cases[] = {
      {"springs torsion --wire-mm 3 --od-mm 5 --coils 3", "--od-mm", "is not above 1"},
      {"springs torsion --wire-mm 3 --od-mm 5 --coils 3 --json", "--od-mm", "is not above 1"},
      {"springs torsion --wire-mm 0.8 --od-mm 3.5 --coils 3", "--od-mm", "is below 4"},
      {"springs extension --wire-mm 1 --od-mm 3 --coils 3", "--od-mm", "is below 4"},
      {"springs torsion --wire-mm 0.8 --od-mm 3.5 --target-nmm-per-rad 100", "--od-mm",
       "is below 4"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils -3", "--coils", "> 0"},
      {"springs torsion --wire-mm 0.4 --od-mm 0.4 --coils 3", "--od-mm", "exceed the wire"},
      {"springs torsion --wire-mm 60 --od-mm 900 --coils 3", "--wire-mm", "≤ 50 mm"},
      {"springs torsion --wire-mm 0.4 --od-mm 5 --coils 3 --min-index 1", "--min-index", "above 1"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("foldhand: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("'") + c.key + "'"), std::string::npos) << c.args << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
  // The floor is the user's: with --min-index 3 the C = 3.375 spring is analysed, and its Wahl
  // factor is the closed form (4C² − C − 1)/(4C(C − 1)) at C = 2.7/0.8.
  const auto j =
      json_of(run("springs torsion --wire-mm 0.8 --od-mm 3.5 --coils 3 --min-index 3 "
                  "--json"));
  const double c = 2.7 / 0.8;
  EXPECT_NEAR(j.at("wahl_ki").get<double>(), (4 * c * c - c - 1) / (4 * c * (c - 1)), 1e-9);
  EXPECT_GT(j.at("max_deflection_deg").get<double>(), 0);
}

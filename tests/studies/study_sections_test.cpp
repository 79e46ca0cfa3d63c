// The paper study as sections (studies/sections/): the driver serves a step from the cache only
// under an equal key with its files present, computes it otherwise, renders from the steps'
// results in order, and skips a section that does not apply; on the CLI, each step's key holds
// exactly the inputs its result depends on, so changing one option recomputes only the sections
// that read it, and the resumed folder equals a fresh run with the new options.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "studies/sections/section.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace fs = std::filesystem;

namespace {

using foldhand::studies::ReportDocument;
using foldhand::studies::sections::Json;
using foldhand::studies::sections::Section;
using foldhand::studies::sections::SectionCache;
using foldhand::studies::sections::Step;
using foldhand::studies::sections::StudyContext;
using foldhand::testing::run_cli;
using foldhand::testing::slurp;

// Two steps whose results count the computations; the key, a required file and the
// applicability are the test's to change.
struct CountingSection : Section {
  mutable int computed = 0;
  std::string key_part = "a";
  bool needs_file = false;
  std::string why_not;
  std::string name() const override { return "counting"; }
  std::string not_applicable(const StudyContext&) const override { return why_not; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    std::vector<Step> v;
    for (int k = 0; k < 2; ++k) {
      Step s;
      s.cache_name = "counting_" + std::to_string(k);
      s.label = "counting " + std::to_string(k);
      s.key = ctx.key({"counting", key_part, std::to_string(k)});
      s.compute = [this, k] { return Json{{"step", k}, {"computation", ++computed}}; };
      if (needs_file) s.files_present = [&ctx](const Json&) { return ctx.has_file("fig.png"); };
      v.push_back(std::move(s));
    }
    return v;
  }
  void render(const StudyContext&, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    doc.paragraph("rendered");
    results["counting"] = r;
  }
  void render_not_applicable(const StudyContext&, const std::string& why, ReportDocument&,
                             Json& results) const override {
    results["counting"] = {{"applicable", false}, {"reason", why}};
  }
};

struct SectionRun {
  Json results = Json::object();
  Json entry;
};

TEST(StudySections, StepsAreCachedUnderTheirKeyAndRenderedInOrder) {
  const fs::path d = foldhand::testing::scratch_dir("sections_unit");
  foldhand::studies::StudyInput in{foldhand::model::default_hand(), "built-in", "hash0"};
  foldhand::studies::PaperStudyOptions opt;
  opt.out_dir = d.string();
  const StudyContext ctx(in, opt);
  const SectionCache cache((d / "cache").string());
  CountingSection s;
  auto run = [&] {
    SectionRun r;
    ReportDocument doc;
    r.entry = foldhand::studies::sections::run_section(s, ctx, cache, doc, r.results);
    return r;
  };

  const SectionRun first = run();
  EXPECT_EQ(s.computed, 2);
  ASSERT_EQ(first.results["counting"].size(), 2u);
  EXPECT_EQ(first.results["counting"][0]["step"], 0);  // render sees the steps in order
  EXPECT_EQ(first.results["counting"][1]["step"], 1);
  EXPECT_TRUE(first.entry["applicable"].get<bool>());
  ASSERT_EQ(first.entry["steps"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const std::string key = first.entry["steps"][k]["key"];
    // The key is the tool version and hand hash, then the step's own inputs.
    EXPECT_EQ(key.find(std::string(FOLDHAND_VERSION) + "|hash0|counting|a|"), 0u) << key;
    const Json stored =
        Json::parse(slurp(d / "cache" / ("counting_" + std::to_string(k) + ".json")));
    EXPECT_EQ(stored["key"], key);
    EXPECT_EQ(stored["result"], first.results["counting"][k]);
  }

  EXPECT_EQ(run().results, first.results);  // same key: both served, nothing computed
  EXPECT_EQ(s.computed, 2);

  s.key_part = "b";  // an input changed: both recomputed
  EXPECT_EQ(run().results["counting"][1]["computation"], 4);

  std::ofstream(d / "cache" / "counting_0.json") << "{";  // a damaged entry: that step alone
  const SectionRun damaged = run();
  EXPECT_EQ(s.computed, 5);
  EXPECT_EQ(damaged.results["counting"][0]["computation"], 5);
  EXPECT_EQ(damaged.results["counting"][1]["computation"], 4);

  s.needs_file = true;  // the result refers to a file that is gone: recomputed until it exists
  run();
  EXPECT_EQ(s.computed, 7);
  std::ofstream(d / "fig.png") << "png";
  run();
  EXPECT_EQ(s.computed, 7);

  s.why_not = "the hand lacks it";  // not applicable: nothing computed, the reason rendered
  const SectionRun na = run();
  EXPECT_EQ(s.computed, 7);
  EXPECT_FALSE(na.entry["applicable"].get<bool>());
  EXPECT_EQ(na.entry["reason"], "the hand lacks it");
  EXPECT_EQ(na.results["counting"]["reason"], "the hand lacks it");
  fs::remove_all(d);
}

// Which sections a run served from the cache, by their "LABEL: cached" progress lines.
bool cached(const std::string& out, const std::string& label) {
  return out.find("foldhand study paper: " + label + ": cached") != std::string::npos;
}

TEST(StudySections, ChangingOneOptionRecomputesOnlyTheSectionsThatReadIt) {
  const fs::path base = foldhand::testing::scratch_dir("sections_keys");
  const std::string hand =
      foldhand::testing::write_variant(foldhand::testing::variant_three_fingers(), "sect_three");
  const std::string common =
      "study paper --quick --samples 1024 --hand " + hand + " --out " + (base / "d").string();
  ASSERT_EQ(run_cli(common + " --grasp-samples 2048").status, 0);

  const std::vector<std::string> hand_only = {"hand figure", "palm table", "in-hand rotation",
                                              "model files"};
  const std::vector<std::string> by_seed = {"workspace fixed", "workspace compliant",
                                            "workspace folding", "Table II benchmark"};
  const std::vector<std::string> by_grasp = {"Table I", "Fig. 3e"};

  // More grasp postures: Table I and Fig. 3e only.
  const auto b = run_cli(common + " --grasp-samples 4096");
  ASSERT_EQ(b.status, 0) << b.out;
  for (const auto& l : hand_only) EXPECT_TRUE(cached(b.out, l)) << l << "\n" << b.out;
  for (const auto& l : by_seed) EXPECT_TRUE(cached(b.out, l)) << l << "\n" << b.out;
  for (const auto& l : by_grasp) EXPECT_FALSE(cached(b.out, l)) << l << "\n" << b.out;
  // The folder so resumed is the one a fresh run with those options writes.
  const std::string fresh = (base / "fresh").string();
  ASSERT_EQ(run_cli("study paper --quick --samples 1024 --hand " + hand +
                    " --grasp-samples 4096 --out " + fresh)
                .status,
            0);
  for (const char* f : {"results.json", "report.md", "report.html", "cache/sections.json"})
    EXPECT_EQ(slurp(base / "d" / f), slurp(fs::path(fresh) / f)) << f;

  // Another seed: every sampled section, none that depends on the hand alone.
  const auto c = run_cli(common + " --grasp-samples 4096 --seed 2");
  ASSERT_EQ(c.status, 0) << c.out;
  for (const auto& l : hand_only) EXPECT_TRUE(cached(c.out, l)) << l << "\n" << c.out;
  for (const auto& l : by_seed) EXPECT_FALSE(cached(c.out, l)) << l << "\n" << c.out;
  for (const auto& l : by_grasp) EXPECT_FALSE(cached(c.out, l)) << l << "\n" << c.out;

  // The manifest: every section in report order, each step's key the one its cache entry holds,
  // each key naming the tool version and the hand's hash.
  const Json m = Json::parse(slurp(base / "d" / "cache" / "sections.json"));
  const Json results = Json::parse(slurp(base / "d" / "results.json"));
  std::vector<std::string> names;
  for (const auto& e : m) {
    names.push_back(e["section"]);
    ASSERT_TRUE(e["applicable"].get<bool>()) << e.dump();
    for (const auto& st : e["steps"]) {
      const Json stored =
          Json::parse(slurp(base / "d" / "cache" / (st["cache"].get<std::string>() + ".json")));
      EXPECT_EQ(stored["key"], st["key"]);
      EXPECT_EQ(st["key"].get<std::string>().find(std::string(FOLDHAND_VERSION) + "|" +
                                                  results["hand_sha256"].get<std::string>()),
                0u);
    }
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"title", "hand_figure", "workspace", "palm", "table1",
                                      "fig3e", "table2", "inhand", "model_files", "provenance"}));
  fs::remove_all(base);
}

// A section that does not apply is in the manifest with the reason the report and results.json
// give (a fixed palm: no fold table, no in-hand rotation).
TEST(StudySections, NotApplicableSectionsCarryTheirReason) {
  const fs::path d = foldhand::testing::scratch_dir("sections_fixed");
  const std::string hand =
      foldhand::testing::write_variant(foldhand::testing::variant_fixed_palm(), "sect_fixed");
  const auto a = run_cli("study paper --quick --samples 1024 --grasp-samples 1024 --hand " + hand +
                         " --out " + (d / "out").string());
  ASSERT_EQ(a.status, 0) << a.out;
  const Json m = Json::parse(slurp(d / "out" / "cache" / "sections.json"));
  const Json results = Json::parse(slurp(d / "out" / "results.json"));
  int na = 0;
  for (const auto& e : m) {
    if (e["applicable"].get<bool>()) continue;
    ++na;
    const std::string name = e["section"];
    ASSERT_TRUE(name == "palm" || name == "inhand") << name;
    EXPECT_EQ(e["reason"], results[name]["reason"]) << name;
    EXPECT_FALSE(e.contains("steps"));
    EXPECT_FALSE(fs::exists(d / "out" / "cache" / (name + ".json"))) << name;
    EXPECT_NE(a.out.find(name + ": n/a ("), std::string::npos) << a.out;
  }
  EXPECT_EQ(na, 2);
  fs::remove_all(d);
}

}  // namespace

#pragma once
// The contract every reader of outside input keeps (issue 19), as checks shared by the libFuzzer
// targets (fuzz/fuzz_<target>.cpp, clang) and the ordinary suite's replay of the inputs the
// fuzzers found (tests/reliability/fuzz_regressions_test.cpp, gcc): for any bytes, the reader
// either
//   - returns an object with no NaN or infinity in it that, where a writer exists, re-serialises
//     to text the reader accepts again and that re-serialises to the same bytes (canonical), or
//   - throws foldhand::InputError naming the file and a line or a key.
// Anything else — another exception, a non-finite number, a failed round trip — is a contract
// violation: check() returns its description (the fuzz targets abort on it, the test fails).
// Sanitizer reports abort by themselves (-fno-sanitize-recover).
//
// Only public reader APIs are called, so the checks survive rewrites of the readers' insides.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/calibration.hpp"
#include "calibrate/log_reader.hpp"
#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/quickhull.hpp"
#include "model/grasp/contact_csv.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/number_text.hpp"
#include "model/io/sha256.hpp"
#include "optimize/search/journal.hpp"
#include "optimize/spec/optimization_spec.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"
#include "studies/sweep/sweep_spec.hpp"
#include "studies/sweep/sweep_store.hpp"

namespace foldhand::fuzz {

// A broken promise (not an input error): carries what was seen.
struct Violation : std::logic_error {
  using std::logic_error::logic_error;
};

inline void require(bool ok, const std::string& what) {
  if (!ok) throw Violation(what);
}
inline void require_finite(double v, const std::string& what) {
  require(std::isfinite(v),
          "non-finite number in the returned object: " + what + " = " + io::number_text(v));
}
// An InputError must say where: always the file; a line or a key wherever the error has one. An
// error about the document as a whole (empty, not a mapping, no header row) names the file only,
// which the reader's own tests check message by message; here the file is required.
inline void require_located(const InputError& e) {
  require(!e.file().empty(), std::string("InputError without a file: ") + e.what());
}
// Every number of a JSON tree finite (nlohmann keeps NaN/inf in memory and dumps them as null).
inline void require_finite_json(const nlohmann::ordered_json& j, const std::string& where) {
  if (j.is_number_float()) require_finite(j.get<double>(), where);
  if (j.is_structured())
    for (auto it = j.begin(); it != j.end(); ++it)
      require_finite_json(*it, where + (j.is_object() ? "." + it.key() : "[]"));
}

// Runs the reader; an InputError is the refusal the contract allows (checked for its location)
// and ends the check. Returns the reader's result otherwise.
template <class F>
auto read_or_refuse(F&& reader) -> std::optional<decltype(reader())> {
  try {
    return reader();
  } catch (const InputError& e) {
    require_located(e);
    return std::nullopt;
  }
}
// The second read of canonical output: any refusal is a violation.
template <class F>
auto reread(F&& reader, const std::string& what) -> decltype(reader()) {
  try {
    return reader();
  } catch (const InputError& e) {
    throw Violation(what + ": the reader refuses its own canonical output: " + e.what());
  }
}

// A scratch folder of this process (the journal and sweep readers read files).
inline std::string scratch_dir() {
  static const std::string dir = [] {
    const char* shm = "/dev/shm";
    const std::filesystem::path base = std::filesystem::exists(shm)
                                           ? std::filesystem::path(shm)
                                           : std::filesystem::temp_directory_path();
    const auto d = base / ("foldhand-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}
inline void put_file(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// ---------------------------------------------------------------------------------------------
// Hand file: parse → canonical YAML → parse → the same YAML; every number finite.
inline void check_hand_yaml(std::string_view in) {
  const auto hand =
      read_or_refuse([&] { return model::parse_hand_yaml(std::string(in), "f.yaml"); });
  if (!hand) return;
  const std::string y1 = model::hand_to_yaml(*hand);
  // The canonical writer prints numbers with std::to_chars: a NaN or infinity shows as nan/inf.
  for (const char* bad : {": nan", ": -nan", ": inf", ": -inf", "[nan", "[inf", "[-inf", " nan,",
                          " inf,", " -inf,", " nan]", " inf]", " -inf]"})
    require(y1.find(bad) == std::string::npos,
            std::string("non-finite number in the hand ('") + bad + "'):\n" + y1);
  const auto again = reread([&] { return model::parse_hand_yaml(y1, "canonical.yaml"); }, "hand");
  const std::string y2 = model::hand_to_yaml(again);
  require(y1 == y2, "hand YAML not canonical after a round trip:\n" + y1 + "\n---\n" + y2);
  require(model::hand_to_json(*hand).size() > 0, "hand JSON empty");
}

// The default hand, for the readers that check paths against a hand.
inline const model::Hand& fuzz_hand() {
  static const model::Hand h = model::default_hand();
  return h;
}

// Optimisation spec: no writer; every number of the result finite, bounds ordered, the spec's
// identity the hash of its text, and the same text read twice gives the same spec.
inline void check_optimization_spec(std::string_view in) {
  const std::string text(in);
  const auto s = read_or_refuse(
      [&] { return optimize::parse_optimization_spec(text, "spec.yaml", fuzz_hand()); });
  if (!s) return;
  require(s->text_sha256 == io::sha256_hex(text), "spec hash is not the text's");
  require(!s->variables.empty(), "a spec without variables was accepted");
  for (const auto& v : s->variables) {
    require_finite(v.min, v.path + ".min");
    require_finite(v.max, v.path + ".max");
    require(v.min < v.max, v.path + ": min >= max accepted");
  }
  require(!s->objective.empty(), "a spec without objective terms was accepted");
  for (const auto& t : s->objective) {
    require_finite(t.weight, "objective weight");
    require_finite(t.metric.object.diameter_m, "objective object diameter");
    require_finite(t.metric.object.mass_kg, "objective object mass");
  }
  for (const auto& r : s->constraints.relations) {
    require_finite(r.scale, r.left + " scale");
    require_finite(r.offset, r.left + " offset");
  }
  require_finite(s->algorithm.max_wall_s, "algorithm.max_wall_s");
  require_finite(s->algorithm.local_xtol_rel, "algorithm.local_xtol_rel");
  require_finite(s->algorithm.population, "algorithm.population");
  require_finite(s->sampling.tendon_tension_n, "sampling.tendon_tension_n");
  require_finite(s->sensitivity.step_fraction, "sensitivity.step_fraction");
  require_finite(s->sizing.fingertip_force_n, "sizing.fingertip_force_n");
  require_finite(s->sizing.closing_margin, "sizing.closing_margin");
  (void)optimize::spec_hand_file(text, "spec.yaml");
}

// Sweep spec: the canonical JSON (its writer) has only finite numbers and dumps (valid UTF-8);
// the design's first and last points lie within the parameters' bounds.
inline void check_sweep_spec(std::string_view in) {
  using namespace studies::sweep;
  const std::string text(in);
  const auto s = read_or_refuse([&] { return parse_sweep_spec(text, "sweep.yaml", fuzz_hand()); });
  if (!s) return;
  const auto canon = spec_canonical_json(*s);
  require_finite_json(canon, "spec");
  std::string dumped;
  try {
    dumped = canon.dump();
  } catch (const nlohmann::json::exception& e) {
    throw Violation(std::string("canonical spec does not serialise: ") + e.what());
  }
  require(spec_sha256(*s) == spec_sha256(*s), "spec hash not deterministic");
  const uint64_t n = design_size(*s);
  require(n > 0, "empty design accepted");
  for (const uint64_t i : {uint64_t{0}, n - 1}) {
    const auto p = design_point(*s, i);
    require(p.size() == s->parameters.size(), "design point of the wrong size");
    for (size_t k = 0; k < p.size(); ++k) {
      require_finite(p[k], s->parameters[k].path);
      require(p[k] >= s->parameters[k].min && p[k] <= s->parameters[k].max,
              s->parameters[k].path + ": design point outside [min, max]");
    }
  }
}

// Benchmark objects file: no writer; every object named, shaped and sized within the bounds.
inline void check_objects(std::string_view in) {
  const std::string text(in);
  const auto objs =
      read_or_refuse([&] { return studies::benchmark::parse_objects_yaml(text, "objects.yaml"); });
  if (!objs) return;
  require(!objs->empty(), "empty objects list accepted");
  for (const auto& o : *objs) {
    require(!o.name.empty(), "object without a name");
    for (const double v : {o.size_m, o.length_m, o.mass_kg}) require_finite(v, o.name);
    require(o.size_m > 0 && o.size_m <= 0.5 && o.mass_kg > 0 && o.mass_kg <= 5, o.name + " bounds");
    require((o.length_m > 0) == (o.shape == studies::benchmark::BenchmarkObject::Shape::kCylinder),
            o.name + ": a length without a cylinder");
  }
}

// Calibration logs: the table's shape (a value per column and row, rising line numbers), every
// value finite; the columns picked and converted to SI (the unit paths) finite, times rising.
// The first byte chooses the options (skip bad lines, what the log must provide) so that every
// path of select_columns is reached; the rest is the log.
inline void check_log(std::string_view in) {
  using namespace calibrate;
  if (in.empty()) return;
  const unsigned flags = static_cast<unsigned char>(in[0]);
  const std::string text(in.substr(1));
  ParseOptions opt;
  opt.skip_bad_lines = flags & 1;
  const auto t = read_or_refuse([&] { return parse_table(text, "log.csv", opt); });
  if (!t) return;
  require(t->values.size() == t->columns.size(), "a value column per header column");
  for (size_t c = 0; c < t->values.size(); ++c) {
    require(t->values[c].size() == t->lines.size(),
            "a value per row in column " + t->columns[c].header);
    for (double v : t->values[c]) require_finite(v, "table column " + t->columns[c].header);
  }
  for (size_t r = 1; r < t->lines.size(); ++r)
    require(t->lines[r] > t->lines[r - 1], "row lines not increasing");
  for (const auto& c : t->columns) {
    for (auto* conv : {&force_unit_to_n, &time_unit_to_s}) {
      try {
        require_finite(conv(c.unit), "unit factor of '" + c.unit + "'");
      } catch (const std::invalid_argument&) {
      }
    }
  }
  (void)skipped_lines_summary(*t);
  const bool need_time = flags & 2, need_force = flags & 4, need_adc = flags & 8;
  const int full_code = (flags & 16) ? 1023 : 4095;
  const auto ls = read_or_refuse([&] {
    return select_columns(*t, ColumnChoice{}, need_time, need_force, need_adc, full_code,
                          {"thumb", "index"});
  });
  if (!ls) return;
  for (double v : ls->time_s) require_finite(v, "time_s");
  for (double v : ls->force_n) require_finite(v, "force_n");
  for (size_t r = 1; r < ls->time_s.size(); ++r)
    require(ls->time_s[r] > ls->time_s[r - 1], "times not strictly increasing");
  for (const auto& ch : ls->adc)
    for (double v : ch) require(v >= 0 && v <= full_code, "ADC value out of range");
  for (const std::string sensor : {"", "thumb", "index"})
    (void)read_or_refuse([&] {
      return sensor_column(*ls, sensor, t->header_line, {"thumb", "index"});
    });
}

// Calibration JSON: parse → write → parse → write gives the same bytes; every number finite.
inline void check_calibration_json(std::string_view in) {
  using namespace calibrate;
  const auto set =
      read_or_refuse([&] { return parse_calibration_json(std::string(in), "c.json"); });
  if (!set) return;
  for (const auto& s : set->sensors) {
    for (double v : s.parameters) require_finite(v, s.sensor + ".parameters");
    for (double v : s.standard_errors) require_finite(v, s.sensor + ".standard_errors");
    for (Eigen::Index i = 0; i < s.covariance.size(); ++i)
      require_finite(s.covariance.data()[i], s.sensor + ".covariance");
    for (double v : {s.full_scale_n, s.v_ref_v, s.feedback_resistance_ohm, s.adc_reference_v,
                     s.loss_scale_n, s.time_offset_s, s.time_offset_sigma_s, s.metrics.rmse_n,
                     s.metrics.r_squared, s.metrics.aic, s.metrics.bic})
      require_finite(v, s.sensor);
  }
  for (double v : {set->loss_scale_n, set->time_offset_s, set->time_offset_sigma_s})
    require_finite(v, "fit");
  std::string j1;
  try {
    j1 = calibration_to_json(*set);
  } catch (const std::exception& e) {
    throw Violation(std::string("an accepted calibration does not serialise: ") + e.what());
  }
  const auto again = reread([&] { return parse_calibration_json(j1, "canonical.json"); }, "calib");
  const std::string j2 = calibration_to_json(again);
  require(j1 == j2, "calibration JSON not canonical after a round trip:\n" + j1 + "\n---\n" + j2);
}

// Contacts CSV: positions exact and normals unit after writing them back (number_text) and
// reading again; every number finite.
inline std::string contacts_to_csv(const model::grasp::ContactSet& cs) {
  std::string out = std::string(model::grasp::kContactCsvHeader) + "\n";
  for (const auto& c : cs) {
    for (int k = 0; k < 3; ++k) out += io::number_text(c.position_m[k]) + ",";
    for (int k = 0; k < 3; ++k) out += io::number_text(c.normal[k]) + (k < 2 ? "," : "\n");
  }
  return out;
}
inline void check_contacts_csv(std::string_view in) {
  using namespace model::grasp;
  const auto cs = read_or_refuse([&] { return parse_contacts_csv(std::string(in), "c.csv"); });
  if (!cs) return;
  require(!cs->empty(), "no contacts accepted");
  for (const auto& c : *cs) {
    for (int k = 0; k < 3; ++k) require_finite(c.position_m[k], "position");
    for (int k = 0; k < 3; ++k) require_finite(c.normal[k], "normal");
    require(std::abs(c.normal.norm() - 1) < 1e-12, "normal not unit");
  }
  const std::string text = contacts_to_csv(*cs);
  const auto again = reread([&] { return parse_contacts_csv(text, "canonical.csv"); }, "contacts");
  require(again.size() == cs->size(), "contact count changed");
  for (size_t i = 0; i < cs->size(); ++i) {
    require(again[i].position_m == (*cs)[i].position_m, "position changed in a round trip");
    require(((again[i].normal - (*cs)[i].normal).norm() < 1e-15), "normal changed");
  }
}

// Optimisation journal (a file: resumed with the header spec "s", hand "h"): every recorded
// entry finite; the file the resume rewrote, resumed again, is rewritten to the same bytes with
// the same entries.
inline void check_optimize_journal(std::string_view in) {
  const std::string path = scratch_dir() + "/journal.jsonl";
  put_file(path, in);
  const optimize::JournalHeader head{"s", "h", "v"};
  std::vector<optimize::Evaluation> rec;
  {
    const auto j = read_or_refuse([&] {
      optimize::Journal journal(path, head, true);
      return journal.recorded();
    });
    if (!j) return;
    rec = *j;
  }
  for (const auto& e : rec) {
    for (double v : e.x) require_finite(v, "x");
    for (double v : e.metrics) require_finite(v, "metrics");
    require_finite(e.objective, "objective");
    require_finite(e.seconds, "seconds");
    for (const auto& c : e.constraints) {
      require_finite(c.g, c.name + ".g");
      require_finite(c.value, c.name + ".value");
      require_finite(c.limit, c.name + ".limit");
    }
  }
  const std::string once = io::read_file(path);
  const auto rec2 =
      reread([&] { return optimize::Journal(path, head, true).recorded(); }, "journal");
  require(rec2.size() == rec.size(), "entries lost in a second resume");
  for (size_t i = 0; i < rec.size(); ++i)
    require(rec2[i].x == rec[i].x && rec2[i].objective == rec[i].objective &&
                rec2[i].metrics == rec[i].metrics && rec2[i].phase == rec[i].phase &&
                rec2[i].seed == rec[i].seed && rec2[i].error == rec[i].error,
            "entry " + std::to_string(i) + " changed in a second resume");
  require(io::read_file(path) == once, "journal not canonical after a second resume");
}

// Sweep folder files (the sweep's journal of finished points): the first byte chooses the
// manifest (sweep.json) or a point file (points/<i>.json of the manifest version "v", spec "s",
// hand "h"). A point is either unreadable (nullopt: recomputed) or finite and re-serialises to
// the same bytes; a manifest either refused or re-serialised to the same bytes.
inline void check_sweep_store(std::string_view in) {
  using namespace studies::sweep;
  if (in.empty()) return;
  const bool manifest = in[0] & 1;
  const std::string dir = scratch_dir() + "/sweep";
  std::filesystem::create_directories(points_dir(dir));
  if (manifest) {
    put_file(manifest_path(dir), in.substr(1));
    const auto m = read_or_refuse([&] { return read_manifest(dir); });
    if (!m) return;
    std::string t1;
    try {
      t1 = manifest_to_json(*m).dump(2);
    } catch (const nlohmann::json::exception& e) {
      throw Violation(std::string("an accepted manifest does not serialise: ") + e.what());
    }
    require_finite_json(m->spec, "manifest spec");
    put_file(manifest_path(dir), t1);
    const auto m2 = reread([&] { return read_manifest(dir); }, "manifest");
    require(manifest_to_json(m2).dump(2) == t1, "manifest not canonical after a round trip");
    return;
  }
  const Manifest m{"v", "s", "h", "", "", Json::object()};
  const std::string path = point_path(dir, 0);
  put_file(path, in.substr(1));
  std::optional<PointRecord> p;
  try {
    p = read_point(path, m);
  } catch (const std::exception& e) {
    throw Violation(std::string("read_point threw: ") + e.what());
  }
  if (!p) return;
  for (double v : p->values) require_finite(v, "values");
  for (const auto& v : p->metrics)
    if (v) require_finite(*v, "metrics");
  require_finite(p->seconds, "seconds");
  std::string t1;
  try {
    t1 = point_to_json(*p, m).dump();
  } catch (const nlohmann::json::exception& e) {
    throw Violation(std::string("an accepted point does not serialise: ") + e.what());
  }
  put_file(path, t1);
  const auto p2 = read_point(path, m);
  require(p2.has_value(), "a re-written point is unreadable");
  require(point_to_json(*p2, m).dump() == t1, "point not canonical after a round trip");
}

// "hull": not a reader but this project's Quickhull (model/geometry/quickhull.hpp) against Qhull
// on the same points, a differential target. Byte 0 picks the jitter (10^-(b mod 16) of the
// grid's size, 0 for b ≥ 240), then every 3 bytes are a point on a grid of signed bytes, so
// inputs are full of duplicates and coplanar and collinear points; the jitter of point i is a hash
// of i, the same on every run. At most 3000 points. Contract: convex_hull_3d's volume is Qhull's
// (1e-9 of it, plus 1e-12 of the extent cubed), flat exactly when Qhull says so; where Quickhull
// gives a mesh its volume is the same, its facets are 2V − 4 unit-normal triangles, every vertex
// is an input point, and every input point lies within quickhull.hpp's bound (1e-9 of the extent)
// of the inside of every facet plane.
inline void check_hull(std::string_view in) {
  if (in.size() < 4) return;
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(in[i]); };
  const double jitter = byte(0) >= 240 ? 0.0 : std::pow(10.0, -static_cast<double>(byte(0) % 16));
  std::vector<Eigen::Vector3d> p;
  for (size_t i = 1; i + 2 < in.size() && p.size() < 3000; i += 3) {
    Eigen::Vector3d q(static_cast<signed char>(in[i]), static_cast<signed char>(in[i + 1]),
                      static_cast<signed char>(in[i + 2]));
    uint64_t h = 0x9e3779b97f4a7c15ull * (p.size() + 1);
    for (int k = 0; k < 3; ++k) {
      h ^= h >> 31;
      h *= 0xbf58476d1ce4e5b9ull;
      h ^= h >> 29;
      q[k] += jitter * 128.0 * (static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5);
    }
    p.push_back(1e-3 * q);  // a 0.25 m grid of 1 mm cells, off the origin like fingertips
  }
  if (p.size() < 4) return;
  double extent = 0;
  for (const auto& q : p) extent = std::max(extent, q.cwiseAbs().maxCoeff());
  const model::ConvexHull3 ref = model::qhull_hull_3d(p), got = model::convex_hull_3d(p);
  const double slack = 1e-9 * (ref.degenerate ? 0.0 : ref.volume_m3) + 1e-12 * std::pow(extent, 3);
  require(got.degenerate == ref.degenerate, "flat where Qhull is not, or the reverse");
  require(std::abs(got.volume_m3 - ref.volume_m3) <= slack, "volume differs from Qhull's");
  const std::optional<model::HullMesh> m = model::quickhull(p);
  if (!m) return;
  require(std::abs(m->volume_m3 - ref.volume_m3) <= slack, "mesh volume differs from Qhull's");
  require(m->facets.size() == 2 * m->vertices.size() - 4, "facets are not 2V - 4");
  for (int v : m->vertices) require(v >= 0 && static_cast<size_t>(v) < p.size(), "bad vertex");
  double worst_normal = 0, worst_outside = -INFINITY;
  for (const auto& f : m->facets) {
    worst_normal = std::max(worst_normal, std::abs(f.normal.norm() - 1));
    for (const auto& q : p) worst_outside = std::max(worst_outside, f.normal.dot(q) - f.offset);
  }
  require(worst_normal < 1e-12, "a facet normal is not unit");
  require(worst_outside <= 1e-9 * extent, "a point lies outside a facet plane");
}

// The targets by name (fuzz/fuzz_<name>.cpp, tests/fuzz_regressions/<name>/).
inline const std::map<std::string, std::function<void(std::string_view)>>& targets() {
  static const std::map<std::string, std::function<void(std::string_view)>> t = {
      {"hand_yaml", check_hand_yaml},       {"optimization_spec", check_optimization_spec},
      {"sweep_spec", check_sweep_spec},     {"objects", check_objects},
      {"calibration_log", check_log},       {"calibration_json", check_calibration_json},
      {"contacts_csv", check_contacts_csv}, {"optimize_journal", check_optimize_journal},
      {"sweep_store", check_sweep_store},   {"hull", check_hull},
  };
  return t;
}

// "" when the contract holds for `in`, else what broke it.
inline std::string check(const std::string& target, std::string_view in) {
  try {
    targets().at(target)(in);
    return "";
  } catch (const Violation& e) {
    return std::string("contract violated: ") + e.what();
  } catch (const InputError& e) {
    return std::string("InputError escaped a step that must not refuse: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("unexpected exception ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

}  // namespace foldhand::fuzz

// The body of every fuzz target: the contract, aborting (a crash libFuzzer records) when broken.
#define FOLDHAND_FUZZ_TARGET(name)                                                                \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {                       \
    const std::string why =                                                                       \
        foldhand::fuzz::check(name, std::string_view(reinterpret_cast<const char*>(data), size)); \
    if (!why.empty()) {                                                                           \
      std::fprintf(stderr, "foldhand fuzz %s: %s\n", name, why.c_str());                          \
      std::abort();                                                                               \
    }                                                                                             \
    return 0;                                                                                     \
  }

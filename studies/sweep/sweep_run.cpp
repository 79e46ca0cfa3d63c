// Running a sweep shard: one atomic file per finished point, resume by skipping them (see
// sweep_run.hpp).
#include "studies/sweep/sweep_run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "model/hand/hand_parameter.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "studies/report_document.hpp"

namespace foldhand::studies::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string duration_text(double s) {
  if (s < 90) return io::fmt("%.1f s", s);
  if (s < 5400) return io::fmt("%.1f min", s / 60);
  return io::fmt("%.1f h", s / 3600);
}

Manifest make_manifest(const SweepInput& in) {
  Manifest m;
  m.version = kVersion;
  m.spec_sha256 = spec_sha256(in.spec);
  m.hand_sha256 = in.hand_sha256;
  m.spec_file = in.spec.file;
  m.hand_file = in.hand_source;
  m.spec = spec_canonical_json(in.spec);
  return m;
}

// A folder already used by a sweep must be this sweep: mixing points of two specs, hands or tool
// versions would give a table whose rows are not comparable.
void check_or_write_manifest(const std::string& dir, const Manifest& m, const model::Hand& hand) {
  const std::string path = manifest_path(dir);
  if (fs::exists(path)) {
    const Manifest old = read_manifest(dir);
    const auto refuse = [&](const char* key, const std::string& was, const std::string& is) {
      throw InputError(path, 0, key,
                       "this folder holds another sweep (" + was + ", this run " + is +
                           "); use another --out or delete the folder");
    };
    if (old.spec_sha256 != m.spec_sha256)
      refuse("spec_sha256", "spec " + old.spec_sha256.substr(0, 12), m.spec_sha256.substr(0, 12));
    if (old.hand_sha256 != m.hand_sha256)
      refuse("hand_sha256", "hand " + old.hand_sha256.substr(0, 12), m.hand_sha256.substr(0, 12));
    if (old.version != m.version) refuse("version", "foldhand " + old.version, m.version);
    return;
  }
  io::make_directories(points_dir(dir));
  io::write_file_atomic(dir + "/hand.yaml", model::hand_to_yaml(hand));
  io::write_file_atomic(path, manifest_to_json(m).dump(2) + "\n");
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t a = 0, b = 0;
    s.k = std::stoi(text.substr(0, slash), &a);
    s.n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw InputError("", 0, "shard", "expected K/N (e.g. 2/4), got '" + text + "'");
  }
  if (s.n < 1 || s.k < 1 || s.k > s.n)
    throw InputError("", 0, "shard", "expected 1 ≤ K ≤ N in K/N, got '" + text + "'");
  return s;
}

bool shard_owns(const Shard& s, uint64_t index) {
  return index % static_cast<uint64_t>(s.n) == static_cast<uint64_t>(s.k - 1);
}

std::string design_csv(const SweepSpec& spec, const Shard& shard) {
  std::string csv = "index";
  for (const auto& p : spec.parameters) csv += "," + csv_field(p.path);
  csv += "\n";
  for (uint64_t i = 0; i < design_size(spec); ++i) {
    if (!shard_owns(shard, i)) continue;
    csv += std::to_string(i);
    for (double v : design_point(spec, i)) csv += "," + number_text(v);
    csv += "\n";
  }
  return csv;
}

std::optional<model::PalmTable> shared_palm_table(const SweepInput& in) {
  bool folding = false;
  for (const auto& m : in.spec.metrics)
    folding = folding || m.config.palm == model::grasp::PalmMode::kFolding;
  if (!folding) return std::nullopt;
  for (const auto& p : in.spec.parameters) {
    if (p.shift.empty() && model::parameter_moves_palm(p.path)) return std::nullopt;
    for (const auto& path : p.shift)  // the table may change
      if (model::parameter_moves_palm(path)) return std::nullopt;
  }
  return model::palm_fold_table(in.hand, model::grasp::GraspOptions{}.palm_table_rows);
}

PointRecord evaluate_point(const SweepInput& in, uint64_t index, int threads,
                           const model::PalmTable* palm_table) {
  const auto t0 = Clock::now();
  PointRecord p;
  p.index = index;
  p.values = design_point(in.spec, index);
  p.metrics.assign(in.spec.metrics.size(), std::nullopt);
  // The source named in a failure reason is the point, not the spec file's path: the path differs
  // between shards started from different folders, and the reason is part of the results table.
  const std::string source = "point " + std::to_string(index);
  try {
    const model::Hand hand =
        model::set_hand_parameters(in.hand, point_hand_values(in.spec, in.hand, p.values), source);
    model::grasp::GraspOptions go;
    go.samples = in.spec.samples;
    go.seed = in.spec.seed;
    go.replicates = in.spec.replicates;
    go.threads = threads;
    const std::vector<double> m =
        palm_table ? optimize::evaluate_metrics(hand, in.spec.metrics, go, palm_table)
                   : optimize::evaluate_metrics(hand, in.spec.metrics, go);
    for (size_t k = 0; k < m.size() && k < p.metrics.size(); ++k)
      if (std::isfinite(m[k])) p.metrics[k] = m[k];
    p.ok = true;
  } catch (const InputError& e) {
    p.reason = e.what();  // set_hand_parameters says "… make an invalid hand: …"
  } catch (const std::exception& e) {
    p.reason = std::string("model failed: ") + e.what();
  }
  p.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return p;
}

SweepRunSummary run_sweep(const SweepInput& in, const SweepRunOptions& opt) {
  const auto t0 = Clock::now();
  const Manifest manifest = make_manifest(in);
  check_or_write_manifest(opt.out_dir, manifest, in.hand);
  const uint64_t total = design_size(in.spec);
  const std::string who =
      "foldhand study sweep" +
      (opt.shard.n > 1 ? io::fmt(" [shard %d/%d]", opt.shard.k, opt.shard.n) : std::string());

  SweepRunSummary sum;
  std::vector<uint64_t> todo;
  for (uint64_t i = 0; i < total; ++i) {
    if (!shard_owns(opt.shard, i)) continue;
    ++sum.owned;
    const std::string path = point_path(opt.out_dir, i);
    if (fs::exists(path)) {
      const auto p = read_point(path, manifest);
      if (p && p->index == i && (p->ok || !opt.retry_failed)) {
        ++sum.resumed;
        if (!p->ok) ++sum.failed;
        continue;
      }
    }
    todo.push_back(i);
  }
  std::cerr << who << ": " << total << " design points, " << sum.owned << " in this shard, "
            << sum.resumed << " already done in " << opt.out_dir << "\n";

  std::optional<model::PalmTable> table;
  if (!todo.empty()) {
    try {
      table = shared_palm_table(in);
    } catch (const std::exception& e) {
      // The base hand's palm has no equilibrium: every folding point fails, with this reason.
      std::cerr << who << ": palm fold table of the base hand failed (" << e.what() << ")\n";
    }
    if (table) std::cerr << who << ": one palm fold table for every point (no palm parameter)\n";
  }
  double computing = 0;  // seconds spent on points of this run, for the ETA
  for (uint64_t i : todo) {
    const PointRecord p = evaluate_point(in, i, opt.threads, table ? &*table : nullptr);
    io::write_file_atomic(point_path(opt.out_dir, i), point_to_json(p, manifest).dump(2) + "\n");
    ++sum.computed;
    if (!p.ok) ++sum.failed;
    computing += p.seconds;
    const uint64_t done = sum.resumed + sum.computed;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta =
        computing / static_cast<double>(sum.computed) * static_cast<double>(sum.owned - done);
    std::cerr << who << ": " << done << "/" << sum.owned << " points"
              << (p.ok ? "" : " (point " + std::to_string(i) + " failed: " + p.reason + ")")
              << ", elapsed " << duration_text(elapsed) << ", ETA " << duration_text(eta)
              << std::endl;
  }
  sum.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::cerr << who << ": computed " << sum.computed << ", resumed " << sum.resumed << ", failed "
            << sum.failed << " of " << sum.owned << " in " << duration_text(sum.seconds) << "\n";
  if (opt.shard.n == 1) {
    sum.report = merge_sweeps({opt.out_dir}, opt.out_dir);
  } else {
    std::cerr << who << ": when every shard is done: foldhand study merge <shard folders> --out "
              << "<folder>\n";
  }
  return sum;
}

}  // namespace foldhand::studies::sweep

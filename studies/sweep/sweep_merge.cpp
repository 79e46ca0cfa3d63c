// Merging sweep folders into one table, plots and report (see sweep_run.hpp).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>

#include "model/io/atomic_file.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "studies/report_document.hpp"
#include "studies/sweep/sweep_run.hpp"

namespace foldhand::studies::sweep {
namespace {

namespace fs = std::filesystem;

// "1, 4–6, 9" for a sorted index list, at most `limit` items before "…".
std::string index_ranges(const std::vector<uint64_t>& v, size_t limit = 20) {
  std::string out;
  size_t items = 0;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (items++ == limit) return out + ", …";
    out += (out.empty() ? "" : ", ") + std::to_string(v[i]);
    if (j > i) out += "–" + std::to_string(v[j]);
    i = j + 1;
  }
  return out;
}

std::string slug(const std::string& label) {
  std::string s;
  for (char c : label) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c));
    if (keep)
      s += c;
    else if (!s.empty() && s.back() != '_')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

std::string short_number(double v) {
  return io::fmt("%.5g", v);
}

struct Column {
  std::string path;
  double min, max;
  int steps;  // 0 for sobol
};

// One PNG per metric: a panel per parameter with every finished point; for grid parameters with
// several levels also the mean over the other parameters at each level (the main effect), which
// for a one-parameter grid is simply the curve.
void plot_metric(const std::string& png, const std::string& label, size_t m,
                 const std::vector<Column>& cols, const std::vector<PointRecord>& points) {
  std::string dat;
  for (const auto& p : points) {
    if (!p.ok || !p.metrics[m]) continue;
    for (double v : p.values) dat += number_text(v) + " ";
    dat += number_text(*p.metrics[m]) + "\n";
  }
  if (dat.empty()) return;  // nothing finished: no plot rather than an empty frame
  std::vector<io::GnuplotData> data = {{"points.dat", dat}};
  const size_t P = cols.size();
  const size_t ncol = P == 1 ? 1 : 2, nrow = (P + ncol - 1) / ncol;
  // The x range is the spec's (padded, so points on the bounds stay off the frame): a region of
  // failed points shows as a gap.
  std::string gp =
      "set termoption noenhanced\nset grid\nset key top left horizontal opaque box\n"
      "set offsets 0, 0, graph 0.15, graph 0.06\n";
  gp += io::fmt("set multiplot layout %zu,%zu title %s\n", nrow, ncol,
                io::gnuplot_quote(label).c_str());
  for (size_t k = 0; k < P; ++k) {
    gp += "set xlabel " + io::gnuplot_quote(cols[k].path) + "\nset ylabel " +
          io::gnuplot_quote(label) + "\n";
    const double pad = 0.04 * (cols[k].max - cols[k].min);
    gp += "set xrange [" + number_text(cols[k].min - pad) + ":" + number_text(cols[k].max + pad) +
          "]\n";
    gp += io::fmt("plot 'points.dat' using %zu:%zu with points pt 7 ps 0.8 title 'points'", k + 1,
                  P + 1);
    if (cols[k].steps > 1 && P > 1) {
      std::map<double, std::pair<double, int>> mean;
      for (const auto& p : points)
        if (p.ok && p.metrics[m]) {
          auto& e = mean[p.values[k]];
          e.first += *p.metrics[m];
          ++e.second;
        }
      std::string eff;
      for (const auto& [x, e] : mean)
        eff += number_text(x) + " " + number_text(e.first / e.second) + "\n";
      const std::string name = io::fmt("effect%zu.dat", k);
      data.push_back({name, eff});
      gp +=
          ", '" + name + "' using 1:2 with linespoints lw 2 title 'mean over the other parameters'";
    } else if (cols[k].steps > 1) {
      gp += ", 'points.dat' using 1:2 with lines lw 2 notitle";
    }
    gp += "\n";
  }
  gp += "unset multiplot\n";
  io::render_png(png, gp, data, 1000, static_cast<int>(380 * nrow + 60));
}

// The shards' points in index order, with what the outputs need from the first manifest.
struct MergedSweep {
  Manifest m0;
  std::vector<std::string> dirs;
  uint64_t total = 0;
  std::vector<Column> cols;
  std::vector<std::string> labels;
  std::vector<PointRecord> all;
  uint64_t n_ok = 0;
  double compute_s = 0;
  std::vector<std::optional<size_t>> best;  // per metric: the index in `all` of its best point
};

// Every manifest names the same spec, hand and version as the first.
std::vector<Manifest> read_matching_manifests(const std::vector<std::string>& dirs) {
  std::vector<Manifest> manifests;
  for (const auto& d : dirs) manifests.push_back(read_manifest(d));
  const Manifest& m0 = manifests.front();
  for (size_t i = 1; i < dirs.size(); ++i) {
    const Manifest& m = manifests[i];
    const auto refuse = [&](const char* what, const std::string& a, const std::string& b) {
      throw InputError(manifest_path(dirs[i]), 0, what,
                       std::string("not the same sweep as ") + dirs[0] + ": " + a + " here, " + b +
                           " there; merge only shards of one spec on one hand");
    };
    if (m.spec_sha256 != m0.spec_sha256)
      refuse("spec_sha256", m.spec_sha256.substr(0, 12), m0.spec_sha256.substr(0, 12));
    if (m.hand_sha256 != m0.hand_sha256)
      refuse("hand_sha256", m.hand_sha256.substr(0, 12), m0.hand_sha256.substr(0, 12));
    if (m.version != m0.version) refuse("version", m.version, m0.version);
  }
  return manifests;
}

// Every point of the sweep exactly once across the folders; duplicates, foreign files and gaps
// reported together, by index.
MergedSweep collect_points(const std::vector<std::string>& dirs) {
  MergedSweep ms;
  ms.dirs = dirs;
  ms.m0 = read_matching_manifests(dirs).front();
  const Manifest& m0 = ms.m0;
  const Json& spec = m0.spec;
  const uint64_t total = ms.total = spec.at("points").get<uint64_t>();
  std::vector<Column>& cols = ms.cols;
  for (const auto& p : spec.at("parameters"))
    cols.push_back({p.at("path").get<std::string>(), p.at("min").get<double>(),
                    p.at("max").get<double>(), p.value("steps", 0)});
  std::vector<std::string>& labels = ms.labels;
  for (const auto& mt : spec.at("metrics")) labels.push_back(mt.at("label").get<std::string>());

  // Collect every point once; report duplicates, foreign files and gaps together, by index.
  std::vector<std::optional<PointRecord>> points(total);
  std::vector<std::string> owner(total);
  std::vector<std::string> duplicates, unreadable;
  for (size_t d = 0; d < dirs.size(); ++d) {
    for (uint64_t i : list_point_files(dirs[d])) {
      const std::string path = point_path(dirs[d], i);
      auto p = i < total ? read_point(path, m0) : std::nullopt;
      if (!p || p->index != i || p->values.size() != cols.size() ||
          p->metrics.size() != labels.size()) {
        unreadable.push_back(path);
        continue;
      }
      if (points[i]) {
        duplicates.push_back(io::fmt("point %llu in %s and %s", static_cast<unsigned long long>(i),
                                     owner[i].c_str(), dirs[d].c_str()));
        continue;
      }
      points[i] = std::move(p);
      owner[i] = dirs[d];
    }
  }
  if (!unreadable.empty()) {
    std::string list;
    for (size_t i = 0; i < unreadable.size() && i < 10; ++i)
      list += (i ? ", " : "") + unreadable[i];
    throw InputError(unreadable.front(), 0, "",
                     "point files that are unreadable or of another sweep: " + list +
                         (unreadable.size() > 10 ? ", …" : ""));
  }
  if (!duplicates.empty()) {
    std::string list;
    for (size_t i = 0; i < duplicates.size() && i < 10; ++i)
      list += (i ? "; " : "") + duplicates[i];
    throw std::runtime_error(
        "study merge: " +
        io::fmt("%zu duplicated point(s) (overlapping shards?): ", duplicates.size()) + list +
        (duplicates.size() > 10 ? "; …" : ""));
  }
  std::vector<uint64_t> missing;
  for (uint64_t i = 0; i < total; ++i)
    if (!points[i]) missing.push_back(i);
  if (!missing.empty())
    throw std::runtime_error("study merge: " +
                             io::fmt("%zu of %llu points missing: ", missing.size(),
                                     static_cast<unsigned long long>(total)) +
                             index_ranges(missing) +
                             " (a shard not finished or not given? rerun it: it resumes)");

  ms.all.reserve(total);
  for (auto& p : points) ms.all.push_back(std::move(*p));
  for (const auto& p : ms.all) {
    ms.n_ok += p.ok;
    ms.compute_s += p.seconds;
  }

  // ---- best point per metric (all metrics are "larger is better": η, MSSV, MVM, instances)
  const std::vector<PointRecord>& all = ms.all;
  std::vector<std::optional<size_t>>& best = ms.best;
  best.resize(labels.size());
  for (size_t m = 0; m < labels.size(); ++m)
    for (size_t i = 0; i < all.size(); ++i)
      if (all[i].ok && all[i].metrics[m] &&
          (!best[m] || *all[i].metrics[m] > *all[*best[m]].metrics[m]))
        best[m] = i;

  return ms;
}

// results.csv: everything that is a pure function of (spec, hand): no timings, no paths.
std::string results_csv(const MergedSweep& ms) {
  std::string csv = "index";
  for (const auto& c : ms.cols) csv += "," + csv_field(c.path);
  for (const auto& l : ms.labels) csv += "," + csv_field(l);
  csv += ",status,reason\n";
  for (const auto& p : ms.all) {
    csv += std::to_string(p.index);
    for (double v : p.values) csv += "," + number_text(v);
    for (const auto& v : p.metrics) csv += "," + (v ? number_text(*v) : std::string());
    csv += std::string(",") + (p.ok ? "ok" : "failed") + "," + csv_field(p.reason) + "\n";
  }
  return csv;
}

Json results_json(const MergedSweep& ms) {
  const Manifest& m0 = ms.m0;
  const auto& [cols, labels, all, best] = std::tie(ms.cols, ms.labels, ms.all, ms.best);
  const uint64_t total = ms.total, n_ok = ms.n_ok;
  Json r;
  r["version"] = m0.version;
  r["spec_file"] = m0.spec_file;
  r["spec_sha256"] = m0.spec_sha256;
  r["hand_file"] = m0.hand_file;
  r["hand_sha256"] = m0.hand_sha256;
  r["spec"] = m0.spec;
  r["merged_from"] = ms.dirs;
  r["points_total"] = total;
  r["points_ok"] = n_ok;
  r["points_failed"] = total - n_ok;
  r["compute_seconds"] = ms.compute_s;
  Json best_j = Json::object();
  for (size_t m = 0; m < labels.size(); ++m)
    if (best[m]) {
      Json b;
      b["index"] = all[*best[m]].index;
      b["value"] = *all[*best[m]].metrics[m];
      for (size_t k = 0; k < cols.size(); ++k)
        b["parameters"][cols[k].path] = all[*best[m]].values[k];
      best_j[labels[m]] = b;
    }
  r["best"] = best_j;
  Json pts = Json::array();
  for (const auto& p : all) {
    Json j;
    j["index"] = p.index;
    for (size_t k = 0; k < cols.size(); ++k) j["parameters"][cols[k].path] = p.values[k];
    j["status"] = p.ok ? "ok" : "failed";
    if (!p.ok) j["reason"] = p.reason;
    for (size_t m = 0; m < labels.size(); ++m)
      j["metrics"][labels[m]] = p.metrics[m] ? Json(*p.metrics[m]) : Json(nullptr);
    pts.push_back(j);
  }
  r["points"] = pts;
  return r;
}

// report.md / report.html; `pngs[m]` the plot of metric m relative to the folder ("" if none).
ReportDocument sweep_report(const MergedSweep& ms, const std::vector<std::string>& pngs,
                            const std::string& plot_error) {
  const Manifest& m0 = ms.m0;
  const Json& spec = m0.spec;
  const auto& [cols, labels, all, best] = std::tie(ms.cols, ms.labels, ms.all, ms.best);
  const uint64_t total = ms.total, n_ok = ms.n_ok;
  const double compute_s = ms.compute_s;
  const std::vector<std::string>& dirs = ms.dirs;
  const std::string design = spec.at("design").get<std::string>();
  ReportDocument doc;
  doc.heading(1, "Design sweep: " + (m0.spec_file.empty() ? std::string("sweep") : m0.spec_file));
  doc.paragraph(io::fmt(
      "%llu points of a %s design over %zu parameter(s) of hand `%s` (canonical "
      "sha256 `%s`); each evaluated with %llu grasp postures (seed %llu, %d "
      "replicates). %llu ok, %llu failed (a variant the hand file refuses, or a "
      "model failure). Parameter values in the unit their key names.",
      static_cast<unsigned long long>(total), design.c_str(), cols.size(), m0.hand_file.c_str(),
      m0.hand_sha256.c_str(), static_cast<unsigned long long>(spec.at("samples").get<uint64_t>()),
      static_cast<unsigned long long>(spec.at("seed").get<uint64_t>()),
      spec.at("replicates").get<int>(), static_cast<unsigned long long>(n_ok),
      static_cast<unsigned long long>(total - n_ok)));
  doc.heading(2, "Design");
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : cols)
      rows.push_back({"`" + c.path + "`", short_number(c.min), short_number(c.max),
                      c.steps ? std::to_string(c.steps) : "—"});
    doc.table({"parameter", "min", "max", "grid steps"}, rows);
    if (design == "sobol")
      doc.paragraph(
          io::fmt("Scrambled Sobol' design, design seed %llu.",
                  static_cast<unsigned long long>(spec.at("design_seed").get<uint64_t>())));
    else
      doc.paragraph("Full grid, row-major: the first parameter varies slowest.");
  }
  doc.heading(2, "Metrics: best point of each");
  {
    std::vector<std::string> header = {"metric", "best value", "point"};
    for (const auto& c : cols) header.push_back(c.path);
    std::vector<std::vector<std::string>> rows;
    for (size_t m = 0; m < labels.size(); ++m) {
      std::vector<std::string> row = {labels[m]};
      if (best[m]) {
        const auto& p = all[*best[m]];
        row.push_back(short_number(*p.metrics[m]));
        row.push_back(std::to_string(p.index));
        for (double v : p.values) row.push_back(short_number(v));
      } else {
        row.insert(row.end(), 2 + cols.size(), "—");
      }
      rows.push_back(row);
    }
    doc.table(header, rows);
    doc.paragraph(
        "η = V_P/V_r (Eq. 5), MSSV and MVM the means of σ_min(G) and √det(GGᵀ) over "
        "grasp instances (Eq. 7–8, G in metres), instances the number of feasible grasps "
        "among the postures; larger is better for all.");
  }
  doc.heading(2, "Plots");
  for (size_t m = 0; m < labels.size(); ++m)
    if (!pngs[m].empty())
      doc.image(pngs[m], labels[m] + (design == "grid" && cols.size() > 1
                                          ? " against each parameter (line: mean over the "
                                            "other parameters at each level)"
                                          : " against each parameter"));
  if (!plot_error.empty()) doc.paragraph("Plots not drawn: " + plot_error);
  doc.heading(2, "Points");
  {
    std::vector<std::string> header = {"point"};
    for (const auto& c : cols) header.push_back(c.path);
    for (const auto& l : labels) header.push_back(l);
    header.push_back("status");
    std::vector<std::vector<std::string>> rows;
    constexpr size_t kMaxRows = 200;
    for (size_t i = 0; i < all.size() && i < kMaxRows; ++i) {
      const auto& p = all[i];
      std::vector<std::string> row = {std::to_string(p.index)};
      for (double v : p.values) row.push_back(short_number(v));
      for (const auto& v : p.metrics) row.push_back(v ? short_number(*v) : "—");
      row.push_back(p.ok ? "ok" : "failed");
      rows.push_back(row);
    }
    doc.table(header, rows);
    if (all.size() > kMaxRows)
      doc.paragraph(
          io::fmt("First %zu of %zu points; all in `results.csv`.", kMaxRows, all.size()));
  }
  if (n_ok < total) {
    doc.heading(2, "Failed points");
    std::vector<std::vector<std::string>> rows;
    for (const auto& p : all)
      if (!p.ok) rows.push_back({std::to_string(p.index), p.reason});
    doc.table({"point", "reason"}, rows);
  }
  doc.heading(2, "Provenance");
  doc.table({"item", "value"},
            {{"foldhand version", m0.version},
             {"spec", m0.spec_file},
             {"spec sha256 (canonical)", m0.spec_sha256},
             {"hand", m0.hand_file},
             {"hand sha256 (canonical YAML, in hand.yaml)", m0.hand_sha256},
             {"grasp seed", std::to_string(spec.at("seed").get<uint64_t>())},
             {"postures per analysis", std::to_string(spec.at("samples").get<uint64_t>())},
             {"merged from", std::to_string(dirs.size()) + " folder(s)"},
             {"compute time (sum over points)", io::fmt("%.1f s", compute_s)}});
  return doc;
}

}  // namespace

std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("", 0, "DIR", "no sweep folders to merge");
  // The same folder twice would duplicate every point; say so rather than list them all.
  std::map<std::string, std::string> canon;
  for (const auto& d : dirs) {
    std::error_code ec;
    const std::string c = fs::weakly_canonical(d, ec).string();
    if (!canon.emplace(c, d).second)
      throw InputError(d, 0, "", "given twice (same folder as " + canon[c] + ")");
  }

  const MergedSweep ms = collect_points(dirs);
  io::make_directories(out_dir);
  io::write_file_atomic(out_dir + "/results.csv", results_csv(ms));
  // The hand the sweep varied, for reproduction (its sha256 is the recorded hand_sha256).
  if (fs::weakly_canonical(dirs[0]) != fs::weakly_canonical(out_dir))
    io::write_file_atomic(out_dir + "/hand.yaml", io::read_file(dirs[0] + "/hand.yaml"));

  // One plot per metric.
  io::make_directories(out_dir + "/plots");
  std::vector<std::string> pngs(ms.labels.size());
  std::string plot_error;
  for (size_t m = 0; m < ms.labels.size(); ++m) {
    const std::string rel = "plots/" + slug(ms.labels[m]) + ".png";
    try {
      plot_metric(out_dir + "/" + rel, ms.labels[m], m, ms.cols, ms.all);
      if (fs::exists(out_dir + "/" + rel)) pngs[m] = rel;
    } catch (const std::exception& e) {
      plot_error = e.what();  // a missing gnuplot must not lose the table
    }
  }
  if (!plot_error.empty()) std::cerr << "foldhand study merge: warning: " << plot_error << "\n";

  io::write_file_atomic(out_dir + "/results.json", results_json(ms).dump(2) + "\n");
  const ReportDocument doc = sweep_report(ms, pngs, plot_error);
  const std::string md = out_dir + "/report.md";
  io::write_file_atomic(md, doc.markdown());
  io::write_file_atomic(out_dir + "/report.html", doc.html("Design sweep"));
  return md;
}

}  // namespace foldhand::studies::sweep

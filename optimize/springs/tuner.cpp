#include "optimize/springs/tuner.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "model/io/input_error.hpp"
#include "optimize/springs/wire_table.hpp"

namespace foldhand::optimize::springs {

namespace {

void require(bool ok, const char* key, const std::string& msg) {
  if (!ok) throw InputError("command line", 0, key, msg);
}

void validate_grid(const GridOptions& g, double max_coils) {
  require(std::isfinite(max_coils) && max_coils > 0, "max_coils", "must be > 0");
  require(std::isfinite(g.od_step_m) && g.od_step_m > 0, "od_step_mm", "must be > 0");
  require(std::isfinite(g.coil_step) && g.coil_step > 0, "coil_step", "must be > 0");
  require(std::isfinite(g.min_coils) && g.min_coils > 0 && g.min_coils <= max_coils, "min_coils",
          "must be > 0 and ≤ max_coils");
  require(std::isfinite(g.min_index) && g.min_index > 1 && g.max_index >= g.min_index, "min_index",
          "need 1 < min_index ≤ max_index");
  require(std::isfinite(g.rate_tolerance) && g.rate_tolerance >= 0, "rate_tolerance_pct",
          "must be ≥ 0");
  for (double w : g.wires_m) require(std::isfinite(w) && w > 0, "wires_mm", "must be > 0");
}

std::vector<double> wires(const GridOptions& g) {
  if (!g.wires_m.empty()) return g.wires_m;
  auto t = standard_wire_diameters_m();
  return {t.begin(), t.end()};
}

// Integer multiples k·step with lo ≤ k·step ≤ hi (a hair of slack so that 5.0 mm on a 0.1 mm grid
// is not lost to rounding).
template <typename F>
void for_grid(double lo, double hi, double step, F&& f) {
  const double eps = 1e-9;
  for (long k = static_cast<long>(std::ceil(lo / step - eps)); k * step <= hi * (1 + eps) + 1e-15;
       ++k) {
    if (k > 0) f(k * step);
  }
}

// Sort key: rate-error band, then larger margin, then smaller error, then the design itself so
// the order is total and reproducible.
template <typename P>
auto rank_key(const P& p, double tol) {
  const double e = std::abs(p.rate_error);
  // Rates equal to 1e-9 (e.g. the same d and D·N) count as equal, so the margin decides.
  const double band = tol > 0 ? std::floor(e / tol) : std::round(e * 1e9);
  return std::make_tuple(band, -p.analysis.stress_margin, e, p.design.wire_diameter_m,
                         p.design.outer_diameter_m, p.design.body_coils);
}

template <typename P>
void keep_best(std::vector<P>& v, std::size_t top_k, double tol) {
  std::sort(v.begin(), v.end(),
            [tol](const P& a, const P& b) { return rank_key(a, tol) < rank_key(b, tol); });
  if (v.size() > top_k) v.resize(top_k);
}

}  // namespace

TorsionSearch propose_torsion_springs(double target, const TorsionSpace& sp, std::size_t top_k) {
  require(std::isfinite(target) && target > 0, "target_nmm_per_rad", "target rate must be > 0");
  require(std::isfinite(sp.max_outer_diameter_m) && sp.max_outer_diameter_m > 0, "max_od_mm",
          "must be > 0");
  require(sp.leg1_m >= 0 && sp.leg2_m >= 0, "leg1_mm", "leg lengths must be ≥ 0");
  require(std::isfinite(sp.working_deflection_rad), "deflection_deg", "must be finite");
  require(!sp.arbor_diameter_m || *sp.arbor_diameter_m > 0, "arbor_mm", "must be > 0");
  require(!sp.max_body_length_m || *sp.max_body_length_m > 0, "max_body_length_mm", "must be > 0");
  require(top_k > 0, "top", "must be ≥ 1");
  validate_grid(sp.grid, sp.max_coils);
  const SpringMaterial& mat = spring_material(sp.material);
  const double d_max_strength = mat.strength.back().d_max_mm * 1e-3;

  TorsionSearch out;
  std::vector<TorsionProposal> all;
  for (double d : wires(sp.grid)) {
    if (d > d_max_strength) continue;
    const double od_lo = (sp.grid.min_index + 1.0) * d;
    const double od_hi = std::min(sp.max_outer_diameter_m, (sp.grid.max_index + 1.0) * d);
    for_grid(od_lo, od_hi, sp.grid.od_step_m, [&](double od) {
      for_grid(sp.grid.min_coils, sp.max_coils, sp.grid.coil_step, [&](double n) {
        ++out.considered;
        TorsionSpringDesign s{d, od, n, sp.leg1_m, sp.leg2_m, sp.material};
        TorsionProposal p;
        p.design = s;
        p.analysis =
            analyse_torsion(s, sp.working_deflection_rad, sp.rate_model, sp.arbor_diameter_m);
        if (!p.analysis.within_allowable() || !p.analysis.fits_arbor) return;
        if (sp.max_body_length_m && p.analysis.wound_body_length_m > *sp.max_body_length_m) return;
        ++out.feasible;
        p.rate_nm_per_rad = p.analysis.rates.of(sp.rate_model);
        p.rate_error = (p.rate_nm_per_rad - target) / target;
        all.push_back(p);
        // Keep memory bounded on large grids.
        if (all.size() > 4096 + top_k) keep_best(all, top_k, sp.grid.rate_tolerance);
      });
    });
  }
  keep_best(all, top_k, sp.grid.rate_tolerance);
  out.proposals = std::move(all);
  return out;
}

std::optional<TorsionProposal> best_torsion_spring(double target, const TorsionSpace& space) {
  auto r = propose_torsion_springs(target, space, 1);
  if (r.proposals.empty()) return std::nullopt;
  return r.proposals.front();
}

ExtensionSearch propose_extension_springs(double target, const ExtensionSpace& sp,
                                          std::size_t top_k) {
  require(std::isfinite(target) && target > 0, "target_n_per_mm", "target rate must be > 0");
  require(std::isfinite(sp.max_outer_diameter_m) && sp.max_outer_diameter_m > 0, "max_od_mm",
          "must be > 0");
  require(std::isfinite(sp.working_extension_m) && sp.working_extension_m >= 0, "extension_mm",
          "must be ≥ 0");
  require(std::isfinite(sp.initial_tension_n) && sp.initial_tension_n >= 0, "initial_tension_n",
          "must be ≥ 0");
  require(!sp.max_free_length_m || *sp.max_free_length_m > 0, "max_free_length_mm", "must be > 0");
  require(top_k > 0, "top", "must be ≥ 1");
  validate_grid(sp.grid, sp.max_coils);
  const SpringMaterial& mat = spring_material(sp.material);
  const double d_max_strength = mat.strength.back().d_max_mm * 1e-3;

  ExtensionSearch out;
  std::vector<ExtensionProposal> all;
  for (double d : wires(sp.grid)) {
    if (d > d_max_strength) continue;
    const double od_lo = (sp.grid.min_index + 1.0) * d;
    const double od_hi = std::min(sp.max_outer_diameter_m, (sp.grid.max_index + 1.0) * d);
    for_grid(od_lo, od_hi, sp.grid.od_step_m, [&](double od) {
      for_grid(sp.grid.min_coils, sp.max_coils, sp.grid.coil_step, [&](double n) {
        ++out.considered;
        ExtensionSpringDesign s;
        s.wire_diameter_m = d;
        s.outer_diameter_m = od;
        s.body_coils = n;
        s.initial_tension_n = sp.initial_tension_n;
        s.material = sp.material;
        ExtensionProposal p;
        p.design = s;
        p.analysis = analyse_extension(s, sp.working_extension_m);
        if (!p.analysis.within_allowable()) return;
        if (sp.max_free_length_m && p.analysis.free_length_m > *sp.max_free_length_m) return;
        ++out.feasible;
        p.rate_n_per_m = p.analysis.rate_n_per_m;
        p.rate_error = (p.rate_n_per_m - target) / target;
        all.push_back(p);
        if (all.size() > 4096 + top_k) keep_best(all, top_k, sp.grid.rate_tolerance);
      });
    });
  }
  keep_best(all, top_k, sp.grid.rate_tolerance);
  out.proposals = std::move(all);
  return out;
}

std::optional<ExtensionProposal> best_extension_spring(double target, const ExtensionSpace& space) {
  auto r = propose_extension_springs(target, space, 1);
  if (r.proposals.empty()) return std::nullopt;
  return r.proposals.front();
}

}  // namespace foldhand::optimize::springs

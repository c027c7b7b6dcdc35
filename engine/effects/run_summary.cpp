#include "bridgemc/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace bridgemc {

namespace {
std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}
}  // namespace

double EffectDaf(EffectKind kind, double dyn_max, double dyn_min, double sta_max, double sta_min) {
  if (kind == EffectKind::kDeflection)
    return std::max(std::abs(dyn_max), std::abs(dyn_min)) /
           std::max(std::abs(sta_max), std::abs(sta_min));
  const double sta = std::abs(sta_max) >= std::abs(sta_min) ? sta_max : sta_min;
  const double dyn = sta > 0 ? dyn_max : dyn_min;
  return dyn / sta;
}

std::string RunSummary::BriefReport() const {
  std::ostringstream s;
  if (!ok) {
    s << "FAILED: " << error;
    return s.str();
  }
  const PointResult* worst = nullptr;
  for (const auto& p : points) {
    if (!worst || p.daf > worst->daf) worst = &p;
  }
  s << "ok, " << steps << " steps in " << Format("%.3f", wall_s) << " s";
  if (worst) s << ", max DAF " << Format("%.4f", worst->daf) << " at " << worst->label;
  s << ", lift-off in " << lift_off_steps << " steps";
  return s.str();
}

std::string RunSummary::FullReport() const {
  std::ostringstream s;
  s << "speed " << Format("%.2f", speed_kmh) << " km/h, A_r " << A_r << " m^3/cycle\n";
  s << BriefReport() << "\n";
  if (!ok) return s.str();
  char line[160];
  s << "\npoint        x (m)    y (m)      DAF   max|w_dyn| (mm)  max|w_sta| (mm)\n";
  for (const auto& p : points) {
    std::snprintf(line, sizeof line, "%-8s %8.3f %8.3f %8.4f %16.4f %16.4f\n", p.label.c_str(), p.x,
                  p.y, p.daf, 1e3 * p.w_dyn_max_abs, 1e3 * p.w_sta_max_abs);
    s << line;
  }
  bool others = false;
  for (const auto& e : effects) others = others || e.kind != EffectKind::kDeflection;
  if (others) {
    s << "\neffect        kind             unit        DAF     dyn max     dyn min     sta max     "
         "sta min\n";
    for (const auto& e : effects) {
      if (e.kind == EffectKind::kDeflection) continue;
      // kN m/m, kN m and kN: a bridge engineer's units.
      std::snprintf(line, sizeof line, "%-12s  %-15s  %-6s %8.4f %11.2f %11.2f %11.2f %11.2f\n",
                    e.label.c_str(), Info(e.kind).name, Info(e.kind).unit + 0, e.daf,
                    1e-3 * e.dyn_max, 1e-3 * e.dyn_min, 1e-3 * e.sta_max, 1e-3 * e.sta_min);
      s << line;
    }
    s << "(moments, reactions and shears in kN m/m, kN m and kN)\n";
  }
  s << "\nwheel   static (kN)   max (kN)   min (kN)      DLC   lift-off steps\n";
  for (const auto& w : wheels) {
    std::snprintf(line, sizeof line, "%-5s %13.3f %10.3f %10.3f %8.4f %16ld\n", w.wheel.c_str(),
                  1e-3 * w.static_N, 1e-3 * w.max_N, 1e-3 * w.min_N, w.dlc, w.lift_off_steps);
    s << line;
  }
  std::snprintf(line, sizeof line, "\nlargest |w| seen on the deck: %.4f mm\n",
                1e3 * w_max_abs_deck);
  s << line;
  if (mean_iterations > 1.0)
    s << "mean coupling iterations per step: " << Format("%.2f", mean_iterations) << "\n";
  return s.str();
}

Json RunSummary::ToJson() const {
  Json j;
  j["ok"] = ok;
  if (!ok) j["error"] = error;
  j["speed_kmh"] = speed_kmh;
  j["A_r"] = A_r;
  Json pts = Json::array();
  for (const auto& p : points) {
    Json q = {{"label", p.label}, {"x", p.x}, {"y", p.y}, {"w_sta_max_abs", p.w_sta_max_abs}};
    if (ok) {
      q["daf"] = p.daf;
      q["w_dyn_max_abs"] = p.w_dyn_max_abs;
      q["t_at_max"] = p.t_at_max;
    } else {
      q["daf"] = nullptr;
      q["w_dyn_max_abs"] = nullptr;
    }
    pts.push_back(q);
  }
  j["points"] = pts;
  Json eff = Json::array();
  for (const auto& e : effects) {
    const EffectKindInfo& info = Info(e.kind);
    Json q = {{"label", e.label}, {"kind", Info(e.kind).name}, {"unit", Info(e.kind).unit}};
    q["x"] = info.at_x ? Json(e.x) : Json(nullptr);
    q["y"] = info.at_y ? Json(e.y) : Json(nullptr);
    q["y0"] = info.strip ? Json(e.y0) : Json(nullptr);
    q["y1"] = info.strip ? Json(e.y1) : Json(nullptr);
    q["support"] = info.at_support ? Json(e.support) : Json(nullptr);
    if (e.kind == EffectKind::kSectionShear) q["side"] = ShearSideName(e.side);
    q["sta_max"] = e.sta_max;
    q["sta_min"] = e.sta_min;
    if (ok) {
      q["daf"] = e.daf;
      q["dyn_max"] = e.dyn_max;
      q["dyn_min"] = e.dyn_min;
    } else {
      q["daf"] = q["dyn_max"] = q["dyn_min"] = nullptr;
    }
    eff.push_back(q);
  }
  j["effects"] = eff;
  Json wh = Json::array();
  for (const auto& w : wheels) {
    wh.push_back({{"wheel", w.wheel},
                  {"static_N", w.static_N},
                  {"max_N", w.max_N},
                  {"min_N", w.min_N},
                  {"dlc", w.dlc},
                  {"lift_off_steps", w.lift_off_steps}});
  }
  j["wheels"] = wh;
  j["lift_off_steps"] = lift_off_steps;
  j["steps"] = steps;
  j["wall_s"] = wall_s;
  j["w_max_abs_deck"] = w_max_abs_deck;
  j["max_contact_N"] = max_contact_N;
  j["mean_iterations"] = mean_iterations;
  return j;
}

}  // namespace bridgemc

#include "bridgemc/accuracy.hpp"

#include <algorithm>
#include <cmath>

#include "bridgemc/case_config.hpp"
#include "bridgemc/motion.hpp"
#include "bridgemc/validation.hpp"
#include "bridgemc/vehicle_model.hpp"

namespace bridgemc {

namespace {

// The rule's constants (accuracy.hpp, 2 and 3), from docs/accuracy.md's convergence study.
constexpr double kRatioAtHalfPercent = 1.25;  // f_cut / f_road for a 0.5 % share of the modes
constexpr double kRatioPerDecade = 1.25;      // and its growth per decade of a smaller share
constexpr double kFloorHz = 30.0;             // the kept modes' least reach
constexpr double kFloorPerVehicleHz = 2.5;    // ... and per the vehicle's highest mode
constexpr double kDtErrorCoefficient = 4.0;   // DAF error (fraction) <= 4 (dt f_road)^2
constexpr double kStepsPerPeriod = 20.0;      // dt's bound per period of f_cut and the vehicle's
constexpr double kLongestDt = 1.0e-3;         // the longest chosen dt (s)

std::string Percent(double fraction) { return Num(100 * fraction) + " %"; }

}  // namespace

bool AccuracyConfig::IsValid(std::string* error) const {
  if (!std::isfinite(daf_tolerance) || daf_tolerance < 1e-4 || daf_tolerance > 0.2)
    return Fail(error, "accuracy.daf_tolerance: must be within 1e-4 .. 0.2 (0.01 is 1 %), got " +
                           Num(daf_tolerance));
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (chosen[i] != "modes" && chosen[i] != "dt")
      return Fail(error, "accuracy.chosen[" + std::to_string(i) + "]: \"" + chosen[i] +
                             "\" is not a setting bridgemc chooses (modes, dt)");
  }
  return true;
}

AccuracyConfig ReadAccuracyConfig(ObjectReader r) {
  AccuracyConfig a;
  r.Optional("daf_tolerance", &a.daf_tolerance);
  if (r.Has("chosen")) {
    const Json& list = r.Array("chosen");
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string())
        throw ConfigError(IndexPath(r.Path("chosen"), i), "must be \"modes\" or \"dt\"");
      a.chosen.push_back(list[i].get<std::string>());
    }
  }
  r.Finish();
  return a;
}

double TopSpeedKmh(const CaseConfig& c) {
  double top = c.run.speed_kmh;
  for (const TrafficEntry& e : c.traffic) top = std::max(top, e.speed_kmh);
  const VehicleConfig& v = c.vehicle;
  if (v.acceleration > 0) {
    // Where the run ends: the approach, the deck and the vehicle (RoadCover's distance).
    const double distance = RoadCover(c);
    top = std::max(top, 3.6 * Motion{top / 3.6, v.acceleration}.SpeedAt(distance));
  }
  return top;
}

bool RoadIsRough(const CaseConfig& c) { return c.road.measured() || c.road.EffectiveAr() > 0; }

AccuracyChoice NeededSettings(const CaseConfig& c, double top_speed_kmh, bool rough) {
  AccuracyChoice a;
  a.daf_tolerance = c.accuracy.daf_tolerance;
  a.top_speed_kmh = top_speed_kmh;
  a.rough = rough;
  const double v = top_speed_kmh / 3.6;
  // The road's content: its shortest wavelength (the series' last term, or n_max for a measured
  // profile), no shorter than the tyre patch averages away, and each defect's length.
  {
    double n = 0;
    if (rough) n = c.road.n_max, a.road_hz_from = "road.n_max";
    if (rough && !c.road.measured() && c.road.terms > 0) {
      n = c.road.terms / c.road.EffectivePeriod(c.deck.length(), RoadCover(c));
      a.road_hz_from = "road.terms";
    }
    if (rough && c.contact.patch_length > 0 && 1.0 / c.contact.patch_length < n) {
      n = 1.0 / c.contact.patch_length;
      a.road_hz_from = "contact.patch_length";
    }
    for (std::size_t i = 0; i < c.road.defects.size(); ++i) {
      if (1.0 / c.road.defects[i].length > n) {
        n = 1.0 / c.road.defects[i].length;
        a.road_hz_from = "road.defects[" + std::to_string(i) + "].length";
      }
    }
    a.road_hz = v * n;
  }
  const VehicleModel vehicle = BuildVehicle(c.vehicle);
  a.vehicle_hz = vehicle.frequencies_hz.empty() ? 0 : vehicle.frequencies_hz.back();
  for (const TrafficEntry& e : c.traffic) {
    if (!e.own_vehicle) continue;
    const VehicleModel other = BuildVehicle(e.vehicle);
    if (!other.frequencies_hz.empty())
      a.vehicle_hz = std::max(a.vehicle_hz, other.frequencies_hz.back());
  }
  // Rule 1: half the tolerance each. Rule 2: the modes.
  const double share = a.daf_tolerance / 2;
  const double ratio =
      std::max(1.0, kRatioAtHalfPercent + kRatioPerDecade * std::log10(0.005 / share));
  const double floor_hz = std::max(kFloorHz, kFloorPerVehicleHz * a.vehicle_hz);
  a.needed_fmax_hz = std::max(floor_hz, ratio * a.road_hz);
  // Rule 3: the time step.
  double dt = kLongestDt;
  if (a.road_hz > 0) dt = std::min(dt, std::sqrt(share / kDtErrorCoefficient) / a.road_hz);
  dt = std::min(dt, 1.0 / (kStepsPerPeriod * a.needed_fmax_hz));
  if (a.vehicle_hz > 0) dt = std::min(dt, 1.0 / (kStepsPerPeriod * a.vehicle_hz));
  // Down to two significant digits (0.452 ms -> 0.45 ms): a step one can read, as long as the
  // rule allows (1 ms / k would cost up to a third more steps).
  const double per_unit = std::pow(10.0, 1 - std::floor(std::log10(dt)));  // an exact power
  a.needed_dt = std::floor(dt * per_unit * (1 + 1e-12)) / per_unit;
  if (a.road_hz > 0) {
    a.reason = "modes to " + Num(ratio) + " x the " + Num(a.road_hz) +
               " Hz at which the wheels meet the road's shortest wavelength (" + a.road_hz_from +
               ") at " + Num(top_speed_kmh) + " km/h, dt for a Newmark error <= " + Percent(share) +
               " there: a " + Percent(a.daf_tolerance) + " DAF tolerance";
  } else {
    a.reason = "a smooth road: modes to " + Num(a.needed_fmax_hz) + " Hz (" +
               (a.needed_fmax_hz > kFloorHz
                    ? "2.5 x the vehicle's highest mode, " + Num(a.vehicle_hz) + " Hz"
                    : "the least bridgemc keeps") +
               "), dt for 20 steps a period: a " + Percent(a.daf_tolerance) + " DAF tolerance";
  }
  return a;
}

AccuracyChoice ChooseSettings(CaseConfig* c, double top_speed_kmh, bool rough) {
  AccuracyChoice a = NeededSettings(*c, top_speed_kmh, rough);
  std::vector<std::string>& chosen = c->accuracy.chosen;
  auto mark = [&](const char* what) {
    if (std::find(chosen.begin(), chosen.end(), what) == chosen.end()) chosen.push_back(what);
  };
  if (c->deck.modes.count == 0 && c->deck.modes.fmax_hz == 0) {
    c->deck.modes.fmax_hz = a.needed_fmax_hz;
    mark("modes");
  }
  if (c->solver.dt == 0) {
    c->solver.dt = a.needed_dt;
    mark("dt");
  }
  std::sort(chosen.begin(), chosen.end());
  a.modes_chosen = std::find(chosen.begin(), chosen.end(), "modes") != chosen.end();
  a.dt_chosen = std::find(chosen.begin(), chosen.end(), "dt") != chosen.end();
  return a;
}

std::string DescribeSettings(const AccuracyChoice& a, int modes, double kept_hz, double dt) {
  const std::string count = modes >= 0 ? std::to_string(modes) + " modes" : "modes";
  return count + (kept_hz > 0 ? " to " + Num(kept_hz) + " Hz" : "") + " (" +
         (a.modes_chosen ? "chosen" : "stated") + "), dt = " + Num(dt) + " s (" +
         (a.dt_chosen ? "chosen" : "stated") + "); needed for a " + Percent(a.daf_tolerance) +
         " DAF tolerance: modes to " + Num(a.needed_fmax_hz) + " Hz, dt <= " + Num(a.needed_dt) +
         " s (" + a.reason + ")";
}

Json SettingsJson(const AccuracyChoice& a, int modes, double kept_hz, double dt) {
  Json j = {{"daf_tolerance", a.daf_tolerance},
            {"modes_chosen", a.modes_chosen},
            {"dt_s", dt},
            {"dt_chosen", a.dt_chosen},
            {"needed_modes_to_hz", a.needed_fmax_hz},
            {"needed_dt_s", a.needed_dt},
            {"top_speed_kmh", a.top_speed_kmh},
            {"road_content_hz", a.road_hz},
            {"road_content_from", a.road_hz_from},
            {"vehicle_highest_hz", a.vehicle_hz},
            {"reason", a.reason}};
  if (modes >= 0) j["modes"] = modes;
  if (kept_hz > 0) j["modes_to_hz"] = kept_hz;
  return j;
}

std::vector<std::string> CoarserThanNeeded(const CaseConfig& c, const AccuracyChoice& a,
                                           double kept_fmax_hz) {
  std::vector<std::string> warnings;
  const std::string why = " for a " + Percent(a.daf_tolerance) + " DAF tolerance at " +
                          Num(a.top_speed_kmh) + " km/h" +
                          (a.road_hz > 0 ? " (road content to " + Num(a.road_hz) + " Hz)" : "");
  // A stated setting within 1 % of what is needed is taken as meant to be it.
  if (!a.modes_chosen && kept_fmax_hz < 0.99 * a.needed_fmax_hz)
    warnings.push_back("deck.modes: the kept modes reach " + Num(kept_fmax_hz) +
                       " Hz, where the effects need modes to " + Num(a.needed_fmax_hz) + " Hz" +
                       why +
                       "; a pier's moment, reaction and shear are the first to fall short "
                       "(leave deck.modes out to have them chosen)");
  if (!a.dt_chosen && c.solver.dt > 1.01 * a.needed_dt)
    warnings.push_back("solver.dt: " + Num(c.solver.dt) + " s is coarser than the " +
                       Num(a.needed_dt) + " s needed" + why +
                       " (leave solver.dt out to have it chosen)");
  // A stated Legendre static basis (deck_config.hpp) does not converge for a moment beside a
  // wheel, whatever the tolerance: said once, with the first such effect.
  if (c.deck.model == DeckModel::kRitzPlate && c.deck.basis.StaticLegendre()) {
    for (const EffectConfig& e : c.effects) {
      if (e.kind != EffectKind::kMomentX && e.kind != EffectKind::kMomentY &&
          e.kind != EffectKind::kStripMoment)
        continue;
      warnings.push_back(
          "deck.basis.static_transverse_terms: " + std::to_string(c.deck.basis.StaticTerms()) +
          " Legendre terms across do not converge for a moment per width or a strip moment near "
          "a wheel (\"" +
          e.label +
          "\" and the like: on the paper's deck 20 terms put M_x 0.9 m beside a wheel 3.8 % above "
          "converged, 40 terms 1 %); leave it out for the static basis's elements across");
      break;
    }
  }
  return warnings;
}

}  // namespace bridgemc

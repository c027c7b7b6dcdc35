// Settings chosen from the accuracy asked for. A case that states no modes (deck.modes) or no
// time step (solver.dt) has them chosen here from its DAF tolerance (accuracy.daf_tolerance,
// 1 % by default) and from what drives the effects' dynamic part: the frequencies at which the
// wheels meet the road's content (speed x the shortest wavelength, filtered by the tyre patch,
// and each defect's length), and the vehicle's own modes. A stated setting is kept and warned
// about when it is coarser than the tolerance needs.
//
// The rule (docs/accuracy.md gives the convergence study it is calibrated on):
//  1. half the tolerance goes to the modes, half to the time step;
//  2. on a rough road, or one with defects, the kept modes reach f_cut = r x f_road, f_road the
//     highest frequency of the road's content at the run's top speed, r = 1.25 for a 0.5 %
//     share and growing by 1.25 per decade of a smaller share (never below 1); never below
//     f_floor = max(30 Hz, 2.5 x the vehicle's highest mode frequency), which alone sets f_cut
//     on a smooth road;
//  3. dt = sqrt(share / 4) / f_road on a rough road (share as a fraction: the Newmark error of
//     the effects falls as (dt f_road)^2, measured 400 (dt f_road)^2 % at worst), never above
//     1 / (20 f_cut), 1 / (20 x the vehicle's highest mode) or 1 ms, and rounded down to two
//     significant digits;
//  4. the choice is a pure function of the configuration (the same case gives the same
//     settings on every machine, so a study file that stores them reproduces its samples).
#pragma once

#include <string>
#include <vector>

#include "bridgemc/json_reader.hpp"

namespace bridgemc {

struct CaseConfig;

struct AccuracyConfig {
  // The largest error the chosen settings allow on any effect's DAF, as a fraction (0.01: 1 %).
  double daf_tolerance = 0.01;
  // Which settings a study file's configuration holds because they were chosen here ("modes",
  // "dt"): written by bridgemc into a stored configuration, so that they are not warned about
  // as stated ones when it is read again.
  std::vector<std::string> chosen;

  bool IsValid(std::string* error) const;
};

AccuracyConfig ReadAccuracyConfig(ObjectReader r);

// What was chosen, and why, for `simulate --json` settings, the study file and the report.
struct AccuracyChoice {
  double daf_tolerance = 0.01;
  double top_speed_kmh = 0;
  bool rough = false;
  // The highest frequency of the road's content the wheels meet (Hz; 0 on a smooth road), and
  // what sets it ("road.n_max", "contact.patch_length", "road.defects[i].length").
  double road_hz = 0;
  std::string road_hz_from;
  double vehicle_hz = 0;  // the vehicle's highest mode
  // The settings the tolerance needs, and whether they were chosen (else stated).
  double needed_fmax_hz = 0, needed_dt = 0;
  bool modes_chosen = false, dt_chosen = false;
  std::string reason;  // one sentence
};

// The settings `c`'s tolerance needs for runs up to top_speed_kmh, on a rough random road (or a
// measured one) or not; c's defects count either way.
AccuracyChoice NeededSettings(const CaseConfig& c, double top_speed_kmh, bool rough);
// The run's top speed (its vehicles' speeds, an acceleration's at the end of the run) and
// whether its road is rough (random or measured; a study's grid roads replace the base's), for
// a case run as it stands.
double TopSpeedKmh(const CaseConfig& c);
bool RoadIsRough(const CaseConfig& c);
// Fills what `c` leaves to the tolerance (deck.modes with neither count nor fmax_hz, solver.dt
// 0) with NeededSettings, adds it to c->accuracy.chosen, and says what it did (a setting in
// accuracy.chosen counts as chosen: a configuration chosen once stays so).
AccuracyChoice ChooseSettings(CaseConfig* c, double top_speed_kmh, bool rough);
// One line for people: the modes (how many, to what frequency) and the step, whether each was
// chosen or stated, and why. `modes` < 0: not known (a study's report, which has no deck: the
// modes are then given by their reach, `kept_hz`, or by `modes` alone when kept_hz is 0).
std::string DescribeSettings(const AccuracyChoice& choice, int modes, double kept_hz, double dt);
// The same as JSON fields (simulate --json settings.accuracy, converge, the study report); a
// field not known is left out.
Json SettingsJson(const AccuracyChoice& choice, int modes, double kept_hz, double dt);
// The warnings for stated settings coarser than `choice` needs: modes that reach
// `kept_fmax_hz`, the configuration's dt.
std::vector<std::string> CoarserThanNeeded(const CaseConfig& c, const AccuracyChoice& choice,
                                           double kept_fmax_hz);

}  // namespace bridgemc

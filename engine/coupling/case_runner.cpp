#include "bridgemc/case_runner.hpp"

#include <stdexcept>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bridgemc/limits.hpp"
#include "bridgemc/motion.hpp"
#include "bridgemc/validation.hpp"
#include "coupling/batch_workspace.hpp"
#include "deck/line_mesh.hpp"
#include "road/road_batch.hpp"

namespace bridgemc {

using internal::RoadBatch;

namespace internal {

struct RunBuffers {
  BatchWorkspace crossing;
  // Every traffic lane's tracks: lane t's left is tracks[2 t], its right tracks[2 t + 1] (made
  // only for independent tracks).
  std::vector<RoadBatch> tracks;
  int terms = -1, width = 0;
  double period = 0, patch = -1;
};

}  // namespace internal

RunWorkspace::RunWorkspace() : buffers_(std::make_unique<internal::RunBuffers>()) {}
RunWorkspace::~RunWorkspace() = default;
RunWorkspace::RunWorkspace(RunWorkspace&&) noexcept = default;
RunWorkspace& RunWorkspace::operator=(RunWorkspace&&) noexcept = default;

namespace {

// Steps of dt per period of a frequency f; refused below kMinStepsPerPeriod, warned about below
// kWarnStepsPerPeriod (Newmark's average acceleration rule lengthens a period by
// (pi^2 / 12) (dt / T)^2: 0.8 % at ten steps a period, 20 % at two).
void CheckPeriod(double f_hz, double dt, const std::string& what,
                 std::vector<std::string>* warnings, const std::string& field = "solver.dt") {
  if (!(f_hz > 0)) return;
  const double steps = 1.0 / (f_hz * dt);
  if (steps < limits::kMinStepsPerPeriod)
    throw ConfigError(field, "solver.dt = " + Num(dt) + " s is " + Num(steps) +
                                 " steps per period of " + what + " (" + Num(f_hz) +
                                 " Hz), which cannot be represented; must be <= " +
                                 Num(1.0 / (limits::kMinStepsPerPeriod * f_hz)) + " s");
  if (steps < limits::kWarnStepsPerPeriod)
    warnings->push_back(
        (field == "solver.dt" ? "" : field + ": ") + "solver.dt: " + Num(dt) + " s is only " +
        Num(steps) + " steps per period of " + what + " (" + Num(f_hz) +
        " Hz); its period is then " +
        Num(100 * 3.14159265358979 * 3.14159265358979 / 12 / (steps * steps)) +
        " % too long (use dt <= " + Num(1.0 / (limits::kWarnStepsPerPeriod * f_hz)) + " s)");
}

}  // namespace

CaseRunner::CaseRunner(const CaseConfig& config) : CaseRunner(config, nullptr) {}

CaseRunner::CaseRunner(const CaseConfig& config, std::shared_ptr<const Deck> modes,
                       const AccuracyChoice* needs)
    : config_(config), modes_(std::move(modes)) {
  config_.ApplyDefaults();  // effects derived from the points follow them
  RequireValid(config_);
  // The settings left to the tolerance, then the checks that need them.
  const bool left =
      (config_.deck.modes.count == 0 && config_.deck.modes.fmax_hz == 0) || config_.solver.dt == 0;
  if ((modes_ || needs) && left)
    throw ConfigError("deck.modes",
                      "shared deck modes or a study's needs for a case that leaves "
                      "its settings to its DAF tolerance: choose them first "
                      "(ChooseSettings)");
  accuracy_ = needs ? *needs : ChooseSettings(&config_, TopSpeedKmh(config_), RoadIsRough(config_));
  if (left) RequireValid(config_);  // again, with what was chosen
  if (!modes_) modes_ = MakeDeck(config_.deck);
  ResolveShearSides();
  CheckMomentResolution();
  const double cover = RoadCover(config_);
  terms_ = config_.road.EffectiveTerms(config_.deck.length(), cover);
  period_ = config_.road.EffectivePeriod(config_.deck.length(), cover);
  coherence_ = TrackCoherence::For(config_.road, terms_, period_);
  if (config_.road.measured()) {
    const MeasuredProfile& p = config_.road.profile;
    measured_ = MeasureSpectrum(p, config_.road.n_max);
    for (int side = 0; side < (p.two_tracks() ? 2 : 1); ++side)
      roughness_[side] = EstimateRoughness(p.x, side == 0 ? p.left : p.right, config_.road.n_max);
  }
  const double dt = config_.solver.dt;
  const double kept_hz = modes_->frequencies_hz()(modes_->count() - 1);
  CheckPeriod(kept_hz, dt, "the highest kept deck mode", &warnings_);
  for (auto& w : CoarserThanNeeded(config_, accuracy_, kept_hz)) warnings_.push_back(std::move(w));
  // Chosen modes fall short only when the basis has none beyond them.
  if (accuracy_.modes_chosen && modes_->count() == modes_->all_frequencies_hz().size() &&
      kept_hz < 0.99 * accuracy_.needed_fmax_hz)
    warnings_.push_back("deck.basis: the tolerance needs modes to " +
                        Num(accuracy_.needed_fmax_hz) + " Hz and the Ritz basis gives them to " +
                        Num(kept_hz) +
                        " Hz only (raise deck.basis.beam_modes or transverse_terms)");
  for (auto& w : CheckVehicle(config_.vehicle, "vehicle")) warnings_.push_back(std::move(w));
  // Rigidities far apart make the Ritz stiffness ill-conditioned: the eigen-solver and the
  // static solves lose digits in proportion (measured on the paper's deck with nu_xy 0: a
  // reaction moved 3e-6 relative at a condition of 9e11 and 4e-5 at 9e12, against 1e-9 or less
  // up to 9e10).
  const double c = modes_->stiffness_condition();
  if (c > limits::kWarnStiffnessCondition && config_.deck.model == DeckModel::kFiniteElement)
    warnings_.push_back(
        "deck: the finite-element stiffness's largest eigenvalue is at most " + Num(c) +
        " times its smallest (the largest element eigenvalue over the lowest mode's; a plate by "
        "its rigidities without shear_rigidity stiffens its shear by a penalty, docs/fe_deck.md): "
        "rounding may move results by up to about " +
        Num(c * 2.2e-16) + " relative");
  else if (c > limits::kWarnStiffnessCondition)
    warnings_.push_back("deck: the rigidities D_x = " + Num(config_.deck.D_x) +
                        ", D_y = " + Num(config_.deck.D_y) + ", D_xy = " + Num(config_.deck.D_xy) +
                        " N m make the Ritz stiffness's largest eigenvalue " + Num(c) +
                        " times its smallest: rounding may move results by about " +
                        Num(c * 2.2e-16) +
                        " relative (a D_y of 1e4 D_x already makes the deck rigid across)");
}

std::vector<std::vector<double>> CaseRunner::QuasiStaticPeaks(
    const std::vector<EffectConfig>& effects, const std::vector<double>& paths_y,
    double step) const {
  return modes_->QuasiStaticPeaks(effects, BuildVehicle(config_.vehicle), paths_y, step);
}

void CaseRunner::ResolveShearSides() {
  // A section shear beside an inner support with side "auto" is taken on the span side where its
  // quasi-static extreme under the case's vehicle on its load path is larger.
  const double path_y = config_.load_paths[config_.run.load_case - 1].y;
  for (EffectConfig& e : config_.effects) {
    if (e.kind != EffectKind::kSectionShear || e.side != ShearSide::kAuto) continue;
    std::vector<EffectConfig> sides(2, e);
    sides[0].side = ShearSide::kLeft;
    sides[1].side = ShearSide::kRight;
    const std::vector<double> extreme =
        QuasiStaticPeaks(sides, {path_y}, config_.solver.static_step)[0];
    e.side = extreme[0] > extreme[1] ? ShearSide::kLeft : ShearSide::kRight;
  }
}

void CaseRunner::CheckMomentResolution() {
  // A moment per unit width vanishes on some lines by the boundary conditions: M_y on the free
  // longitudinal edges (y = 0 and y = width), M_x on the simply supported ends (x = 0 and x =
  // L). What the static basis gives there is its truncation error alone, so the same kind of
  // effect at the effect's other coordinate on those lines measures the basis's resolution of
  // it. An effect on such a line is refused (its DAF would be the ratio of two errors); one whose
  // quasi-static peak is within 3 times that resolution, on any load path, is warned about with
  // the numbers. One solve and one pass per load path for every such effect at once.
  const double width = config_.deck.width, length = config_.deck.length();
  if (config_.deck.model == DeckModel::kFiniteElement) {
    // The elements' moments are no basis's truncation (their error is the mesh's, O(h) at a
    // boundary): only an effect on a line where it vanishes by the boundary condition is
    // refused, M_y on a free edge, M_x on a square end (on a skewed end M_x is not zero).
    for (std::size_t i = 0; i < config_.effects.size(); ++i) {
      const EffectConfig& e = config_.effects[i];
      const bool my = e.kind == EffectKind::kMomentY;
      if (!my && e.kind != EffectKind::kMomentX) continue;
      const double along = my ? e.y : e.x, extent = my ? width : length;
      if (!my && config_.deck.fe.skew_deg != 0) continue;
      if (std::abs(along) <= 1e-9 * extent || std::abs(along - extent) <= 1e-9 * extent)
        throw ConfigError("effects[" + std::to_string(i) + "]",
                          Info(e.kind).name + std::string(" \"") + e.label + "\" at (" + Num(e.x) +
                              ", " + Num(e.y) + ") m lies on " +
                              (my ? "a free edge, where moment_y is zero"
                                  : "a simply supported end, where moment_x is zero") +
                              " by the boundary condition, so its DAF would be noise");
    }
    // A section between node columns is the elements' moment integrated along it, about P h / 4
    // low under a wheel at the section (docs/fe_deck.md): said, with the nearest columns.
    const internal::LineMesh& mesh = modes_->line_mesh();
    for (std::size_t i = 0; i < config_.effects.size(); ++i) {
      const EffectConfig& e = config_.effects[i];
      if (e.kind != EffectKind::kSectionMoment && e.kind != EffectKind::kStripMoment) continue;
      const double u = e.x - config_.deck.LineStart(width / 2);
      if (mesh.NodeAt(u) >= 0) continue;
      int element = 0;
      double s = 0;
      mesh.Locate(u, &element, &s);
      const double shift = e.x - u;
      warnings_.push_back(
          "effects[" + std::to_string(i) + "]: " + Info(e.kind).name + " \"" + e.label +
          "\" at x = " + Num(e.x) + " m lies between the mesh's node columns (x = " +
          Num(shift + mesh.node_x()[element]) + " and " + Num(shift + mesh.node_x()[element + 1]) +
          " m): its moment is the elements', up to about a wheel's load x " +
          Num(mesh.element_length(element) / 4) +
          " m low with a wheel at the section; put it on a column or give a finer "
          "deck.mesh.element_size");
    }
    return;
  }
  std::vector<std::size_t> which;
  std::vector<EffectConfig> probes;  // per effect: itself, then on both lines
  for (std::size_t i = 0; i < config_.effects.size(); ++i) {
    const EffectConfig& e = config_.effects[i];
    const bool my = e.kind == EffectKind::kMomentY;
    if (!my && e.kind != EffectKind::kMomentX) continue;
    which.push_back(i);
    for (int k = 0; k < 3; ++k) {
      probes.push_back(e);
      if (k > 0) (my ? probes.back().y : probes.back().x) = k == 1 ? 0.0 : (my ? width : length);
    }
  }
  if (which.empty()) return;
  std::vector<double> paths;
  for (const LoadPath& path : config_.load_paths) paths.push_back(path.y);
  // Peaks for a warning: a 0.1 m step (or the case's, if finer) resolves them to a few 0.1 %.
  const std::vector<std::vector<double>> peaks =
      QuasiStaticPeaks(probes, paths, std::max(config_.solver.static_step, 0.1));
  for (std::size_t w = 0; w < which.size(); ++w) {
    const std::size_t i = which[w];
    const EffectConfig& e = config_.effects[i];
    const bool my = e.kind == EffectKind::kMomentY;
    const double along = my ? e.y : e.x, extent = my ? width : length;
    const char* line = my ? "a free edge, where moment_y is zero"
                          : "a simply supported end, where moment_x is zero";
    double worst = -1, peak_at_worst = 0, error_at_worst = 0;
    std::string path_at_worst;
    for (std::size_t p = 0; p < paths.size(); ++p) {
      const double peak = peaks[p][3 * w],
                   error = std::max(peaks[p][3 * w + 1], peaks[p][3 * w + 2]);
      const double ratio = peak > 0 ? error / peak : std::numeric_limits<double>::infinity();
      if (ratio > worst)
        worst = ratio, peak_at_worst = peak, error_at_worst = error,
        path_at_worst = config_.load_paths[p].name;
    }
    const std::string what = Info(e.kind).name + std::string(" \"") + e.label + "\" at (" +
                             Num(e.x) + ", " + Num(e.y) + ") m";
    const std::string unit = Info(e.kind).unit;
    if (std::abs(along) <= 1e-9 * extent || std::abs(along - extent) <= 1e-9 * extent)
      throw ConfigError("effects[" + std::to_string(i) + "]",
                        what + " lies on " + line +
                            " by the boundary condition; what the static basis gives there (" +
                            Num(peak_at_worst) + " " + unit + " on load path \"" + path_at_worst +
                            "\") is its truncation error, so its DAF would be noise");
    if (worst * 3 > 1)
      warnings_.push_back("effects[" + std::to_string(i) + "]: " + what +
                          ": its quasi-static peak on load path \"" + path_at_worst + "\" is " +
                          Num(peak_at_worst) + " " + unit +
                          ", within 3 times what the static basis gives on " + line + " (" +
                          Num(error_at_worst) + " " + unit +
                          ", its truncation error there): its DAF is uncertain by as much (raise "
                          "deck.basis.static_transverse_terms, or place it away from the line)");
  }
}

std::vector<std::string> CaseRunner::CheckVehicle(const VehicleConfig& config,
                                                  const std::string& field) const {
  std::vector<std::string> warnings;
  const VehicleModel vehicle = BuildVehicle(config);
  if (!vehicle.frequencies_hz.empty())
    CheckPeriod(vehicle.frequencies_hz.back(), config_.solver.dt,
                "the vehicle's highest mode (its masses and stiffnesses)", &warnings, field);
  return warnings;
}

std::vector<std::string> CaseRunner::CheckSpeed(double speed_kmh, bool rough,
                                                const std::string& field) const {
  std::vector<std::string> warnings;
  std::string error;
  if (!RunSizeIsValid(config_, speed_kmh, field, &error)) throw ConfigError(error);
  if (speed_kmh > limits::kWarnSpeedKmh)
    warnings.push_back(field + ": " + Num(speed_kmh) + " km/h is beyond any truck's speed");
  if ((rough || config_.road.measured()) && terms_ > 0) {
    // The road's shortest wavelength must be sampled in time as the wheels roll over it, at the
    // highest speed of the run (an accelerating vehicle's when it leaves).
    const double distance = config_.deck.extent() + config_.vehicle.Length() +
                            ApproachFor(config_, config_.vehicle, speed_kmh);
    const double top_kmh =
        3.6 * std::max(speed_kmh / 3.6,
                       Motion{speed_kmh / 3.6, config_.vehicle.acceleration}.SpeedAt(distance));
    const double wavelength = period_ / terms_;
    const double per_wave = wavelength / (top_kmh / 3.6 * config_.solver.dt);
    if (per_wave < 2)
      throw ConfigError(field, Num(top_kmh) + " km/h with solver.dt = " + Num(config_.solver.dt) +
                                   " s samples the road's shortest " + "wavelength (" +
                                   Num(wavelength) + " m) " + Num(per_wave) +
                                   " times: it is aliased (needs >= 2; lower dt or road.n_max)");
    if (per_wave < 4)
      warnings.push_back(field + ": the road's shortest wavelength (" + Num(wavelength) +
                         " m) passes in only " + Num(per_wave) + " time steps");
    if (distance > period_ && !config_.road.measured())
      warnings.push_back("road.period: the road repeats every " + Num(period_) +
                         " m, and the vehicle drives " + Num(distance) +
                         " m (approach, deck and its own length): it meets the same "
                         "profile twice; lengthen road.period");
  }
  // A defect must be sampled in time as well: its length passes in so many steps (the same
  // rule as the road's shortest wavelength, at the run's speed).
  for (std::size_t i = 0; i < config_.road.defects.size(); ++i) {
    const double per_length =
        config_.road.defects[i].length / (speed_kmh / 3.6 * config_.solver.dt);
    const std::string f = "road.defects[" + std::to_string(i) + "].length";
    if (per_length < 2)
      throw ConfigError(f, Num(speed_kmh) + " km/h with solver.dt = " + Num(config_.solver.dt) +
                               " s crosses it in " + Num(per_length) +
                               " time steps (needs >= 2; lower dt or lengthen it)");
    if (per_length < 4)
      warnings.push_back(f + ": crossed in only " + Num(per_length) + " time steps at " +
                         Num(speed_kmh) + " km/h");
  }
  if (!config_.road.defects.empty() && config_.contact.patch_length > 0)
    warnings.push_back(
        "road.defects: the tyre patch averages the random road, not the defects (each wheel "
        "meets a defect as a point contact)");
  return warnings;
}

namespace {

// A finite-element deck's share (deck/fe/fe_deck.hpp) at the mesh its element size gives (the
// starting mesh when it is chosen: a finer one is bounded by kMaxFeNodes): the sparse stiffness
// and mass, a Cholesky factor and the eigen-solver's LU (their fill bounded as a band of the
// mesh's shorter side), the Lanczos basis, and per wheel line its tracks and the residual pairs
// (dense, two DOFs per node column).
double FeDeckBytes(const DeckConfig& deck, double tracks, double modes, double points) {
  long mesh_columns = 0, mesh_rows = 0;
  FeMeshSize(deck, &mesh_columns, &mesh_rows);
  const double columns = static_cast<double>(mesh_columns), rows = static_cast<double>(mesh_rows);
  // DOFs a node: three on a slab, five on a girder deck (fe_deck.hpp, invariant 8).
  const double per_node = deck.fe.girders.empty() ? 3 : 5;
  const double dofs = per_node * columns * rows;
  const double band = per_node * std::min(columns, rows) + per_node;
  double bytes = 2 * 12 * 9 * per_node * dofs;           // K and M (compressed: 9 nodes a column)
  bytes += 2 * 12 * dofs * band;                         // the factors
  bytes += 8 * dofs * (2 * modes + 21);                  // the Lanczos basis (ncv vectors)
  const double line = 2 * columns;                       // a line's DOFs
  bytes += 8 * tracks * line * (modes + points);         // mode and residual tracks
  bytes += 8 * tracks * (tracks + 1) / 2 * line * line;  // residual pairs
  return bytes;
}

}  // namespace

double PlannedMemoryBytes(const CaseConfig& c, int threads, double history_steps) {
  const double n = static_cast<double>(c.deck.basis.beam_modes) * c.deck.basis.transverse_terms;
  const double elements = static_cast<double>(c.deck.spans.size()) * c.deck.basis.elements_per_span;
  const double ndof = 2 * (elements + 1);
  const double modes = c.deck.modes.fmax_hz > 0 ? n : std::min<double>(n, c.deck.modes.count);
  const double points = static_cast<double>(c.points.size());
  double contacts = c.traffic.empty() ? c.vehicle.ContactCount() : 0;
  for (const TrafficEntry& e : c.traffic)
    contacts += e.own_vehicle ? e.vehicle.ContactCount() : c.vehicle.ContactCount();
  const double tracks = std::min(contacts, 2.0 * c.deck.basis.transverse_terms + contacts);
  double bytes = 0;
  if (c.deck.model == DeckModel::kFiniteElement) {
    // Modes up to fmax_hz are planned as 200 (the paper deck's accurate default keeps about 85).
    bytes =
        FeDeckBytes(c.deck, contacts, c.deck.modes.count > 0 ? c.deck.modes.count : 200.0, points);
  } else {
    bytes = 8 * 4 * n * n;                                 // Ritz stiffness, factor, eigensolver
    bytes += 8 * 4 * ndof * ndof;                          // the beam eigenproblem
    bytes += 8 * tracks * ndof * (modes + points);         // mode and residual tracks
    bytes += 8 * tracks * (tracks + 1) / 2 * ndof * ndof;  // residual pairs
  }
  const double terms =
      c.road.phases.empty() && c.road.terms == 0
          ? std::ceil(c.road.n_max * c.road.EffectivePeriod(c.deck.length(), RoadCover(c)))
          : c.road.EffectiveTerms(c.deck.length(), RoadCover(c));
  double grid = 64;
  while (grid < 16 * terms + 2) grid *= 2;
  bytes += threads * 2 * grid * 48;  // two track profiles per thread
  bytes += history_steps * (2 + points + contacts) * 8;
  return bytes;
}

void RequireMemory(double bytes, const std::string& field) {
  double limit = limits::kMaxMemoryBytes;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) limit = std::min(limit, 0.5 * static_cast<double>(pages) * page);
  if (bytes > limit)
    throw ConfigError(field, "the run would plan to hold " + Num(bytes / (1 << 20)) +
                                 " MiB, more than the " + Num(limit / (1 << 20)) +
                                 " MiB allowed (fewer threads, a shorter history or a smaller "
                                 "basis)");
}

std::shared_ptr<Crossing> CaseRunner::MakeCrossingFor(double mass, double path_y,
                                                      double speed_kmh) const {
  const VehicleConfig vehicle = mass > 0 ? config_.vehicle.WithMass(mass) : config_.vehicle;
  if (config_.traffic.empty()) return MakeCrossing(config_, modes_, vehicle, path_y);
  const double v = speed_kmh > 0 ? speed_kmh : config_.run.speed_kmh;
  return std::make_shared<Crossing>(modes_, config_.TrafficFor(vehicle, path_y, v), config_.effects,
                                    config_.solver, config_.contact);
}

bool CaseRunner::TrafficDependsOnSpeed() const {
  if (config_.traffic.empty()) return false;
  return config_.TrafficFor(config_.vehicle, config_.load_paths[0].y, config_.run.speed_kmh)
      .speed_dependent();
}

std::vector<VehicleConfig> CaseRunner::VehiclesFor(double mass) const {
  const VehicleConfig vehicle = mass > 0 ? config_.vehicle.WithMass(mass) : config_.vehicle;
  if (config_.traffic.empty()) return {vehicle};
  std::vector<VehicleConfig> out;
  for (const TrafficEntry& e : config_.traffic) out.push_back(e.own_vehicle ? e.vehicle : vehicle);
  return out;
}

int BatchWidth(int count) {
  for (int w : {1, 2, 4, 8, 16}) {
    if (count <= w) return w;
  }
  return 0;
}

std::vector<const RoadBatch*> CaseRunner::BuildRoads(const Crossing& crossing,
                                                     std::span<const RoadSample> roads, int width,
                                                     RunWorkspace* ws) const {
  internal::RunBuffers& w = ws->buffers();
  const int count = static_cast<int>(roads.size());
  const double patch = config_.contact.patch_length;
  const bool measured = config_.road.measured();
  const bool independent = measured ? config_.road.profile.two_tracks() : !roads[0].right.empty();
  const int lanes = crossing.road_tracks() / 2;
  if (w.terms != terms_ || w.period != period_ || w.patch != patch || w.width != width) {
    w.tracks.clear();
    w.terms = terms_, w.period = period_, w.patch = patch, w.width = width;
  }
  // A grid per track in use (the right ones made when a road has independent tracks).
  if (static_cast<int>(w.tracks.size()) < 2 * lanes) w.tracks.resize(2 * lanes);
  for (int t = 0; t < lanes; ++t) {
    for (int side = 0; side < (independent ? 2 : 1); ++side) {
      RoadBatch& b = w.tracks[2 * t + side];
      if (b.lanes() != width) b = RoadBatch(terms_, period_, patch, width);
      b.SetDefects(config_.road.defects);  // every track crosses them
    }
  }
  for (int l = 0; l < width; ++l) {
    for (int t = 0; t < lanes; ++t) {
      for (int side = 0; side < (independent ? 2 : 1); ++side) {
        RoadBatch& b = w.tracks[2 * t + side];
        if (l >= count) {
          b.Flatten(l);  // padding lanes: a flat road, results dropped
          continue;
        }
        if (measured) {
          b.BuildSpectrum(l, measured_.tracks[side].data(),
                          measured_.mean[side]);  // one lane (CaseConfig::IsValid)
          continue;
        }
        const RoadSample& r = roads[l];
        const auto& more = side == 0 ? r.lanes_left : r.lanes_right;
        if (t > 0 && t - 1 >= static_cast<int>(more.size())) {
          // A smooth road needs no phases; a rough one must have drawn every lane's.
          if (r.A_r != 0)
            throw std::logic_error("a road sample lacks the phases of traffic lane " +
                                   std::to_string(t + 1));
          b.Flatten(l);
          continue;
        }
        const std::vector<double>& phases = t == 0 ? (side == 0 ? r.left : r.right) : more[t - 1];
        b.Build(l, r.A_r, phases.data());
      }
    }
  }
  std::vector<const RoadBatch*> tracks(2 * lanes);
  for (int t = 0; t < lanes; ++t) {
    tracks[2 * t] = &w.tracks[2 * t];
    tracks[2 * t + 1] = &w.tracks[2 * t + (independent ? 1 : 0)];
  }
  return tracks;
}

RunSummary CaseRunner::Run(const Crossing& crossing, double speed_kmh, const RoadSample& road,
                           RunWorkspace* ws, StepObserver* observer,
                           const VehicleVariant* variant) const {
  const std::span<const VehicleVariant* const> variants =
      variant ? std::span<const VehicleVariant* const>(&variant, 1)
              : std::span<const VehicleVariant* const>();
  RunSummary s;
  if (!observer) {
    RunBatch(crossing, speed_kmh, {&road, 1}, ws, {&s, 1}, variants);
    return s;
  }
  // An observed run is a batch of one, on width-1 profiles.
  const auto tracks = BuildRoads(crossing, {&road, 1}, 1, ws);
  crossing.RunBatch(speed_kmh / 3.6, tracks, &ws->buffers().crossing, {&s, 1}, observer, variants);
  s.A_r = road.A_r;
  return s;
}

void CaseRunner::RunBatch(const Crossing& crossing, double speed_kmh,
                          std::span<const RoadSample> roads, RunWorkspace* ws,
                          std::span<RunSummary> out,
                          std::span<const VehicleVariant* const> variants) const {
  if (out.size() != roads.size())
    throw std::logic_error("a batch of " + std::to_string(roads.size()) +
                           " roads needs as many summaries, not " + std::to_string(out.size()));
  const int width = BatchWidth(static_cast<int>(roads.size()));
  const auto tracks = BuildRoads(crossing, roads, width, ws);
  crossing.RunBatch(speed_kmh / 3.6, tracks, &ws->buffers().crossing, out, nullptr, variants);
  for (std::size_t l = 0; l < roads.size(); ++l) out[l].A_r = roads[l].A_r;
}

}  // namespace bridgemc

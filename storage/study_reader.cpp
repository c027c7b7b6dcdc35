#include "study_reader.hpp"

#include <cmath>

#include "migrations.hpp"
#include "packed_results.hpp"
#include "schema.hpp"

namespace bridgemc::storage {

StudyRow StudyReader::Study() {
  Statement s = c_.db.Prepare(
      "SELECT id, name, config_json, master_seed, program_version, state, samples_budget, "
      "created_at, "
      "started_at, finished_at, runner_pid, runner_host, last_error" +
      std::string(c_.version >= kChecksumVersion ? ", config_digest" : "") +
      " FROM studies WHERE id = ?");
  s.Bind(1, c_.study_id);
  if (!s.Step())
    throw SqliteError(SQLITE_CORRUPT,
                      c_.db.path() + ": holds no study of id " + std::to_string(c_.study_id));
  StudyRow r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.config_json = s.Text(2);
  r.master_seed = s.Int(3);
  r.program_version = s.Text(4);
  const auto state = ParseStudyState(s.Text(5));
  if (!state)
    throw SqliteError(SQLITE_CORRUPT,
                      c_.db.path() + ": studies.state \"" + s.Text(5) + "\" is not a state");
  r.state = *state;
  r.samples_budget = s.Int(6);
  r.created_at = s.Text(7);
  r.started_at = s.Text(8);
  r.finished_at = s.Text(9);
  r.runner_pid = s.Int(10);
  r.runner_host = s.Text(11);
  r.last_error = s.Text(12);
  if (c_.version >= kChecksumVersion) r.config_digest = s.Text(13);
  return r;
}

std::vector<CellRow> StudyReader::Cells() {
  Statement s = c_.db.Prepare(
      "SELECT id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, load_path_y, "
      "vehicle_mass_kg, samples_budget, state, n_used, traffic FROM cells WHERE study_id = ? "
      "ORDER BY cell_index");
  s.Bind(1, c_.study_id);
  std::vector<CellRow> cells;
  while (s.Step()) {
    CellRow c;
    c.id = s.Int(0);
    c.cell_index = static_cast<int>(s.Int(1));
    c.road_class = s.Text(2);
    c.A_r_nominal = s.Double(3);
    c.speed_kmh = s.Double(4);
    c.load_path = s.Text(5);
    c.load_path_y = s.Double(6);
    c.vehicle_mass_kg = s.Double(7);
    c.samples_budget = static_cast<int>(s.Int(8));
    c.state = s.Text(9);
    c.n_used = s.IsNull(10) ? -1 : static_cast<int>(s.Int(10));
    c.traffic = s.Text(11);
    cells.push_back(c);
  }
  return cells;
}

EffectKind StudyReader::KindOf(const std::string& text, const std::string& label) const {
  const auto kind = ParseEffectKind(text);
  if (!kind)
    throw SqliteError(SQLITE_CORRUPT, c_.db.path() + ": effect " + label + " has kind \"" + text +
                                          "\", not a kind");
  return *kind;
}

std::vector<EffectRow> StudyReader::Effects() {
  Statement s = c_.db.Prepare(
      "SELECT id, effect_index, label, kind, x, y, y0, y1, support, side FROM effects WHERE "
      "study_id = ? ORDER BY effect_index");
  s.Bind(1, c_.study_id);
  std::vector<EffectRow> effects;
  auto value = [&](int col) -> std::optional<double> {
    if (s.IsNull(col)) return std::nullopt;
    return s.Double(col);
  };
  while (s.Step()) {
    EffectRow e;
    e.id = s.Int(0);
    e.effect_index = static_cast<int>(s.Int(1));
    e.label = s.Text(2);
    e.kind = KindOf(s.Text(3), e.label);
    e.x = value(4), e.y = value(5), e.y0 = value(6), e.y1 = value(7);
    if (!s.IsNull(8)) e.support = static_cast<int>(s.Int(8));
    if (!s.IsNull(9)) {
      e.side = ParseShearSide(s.Text(9));
      if (!e.side)
        throw SqliteError(SQLITE_CORRUPT, c_.db.path() + ": effect " + e.label + " has side \"" +
                                              s.Text(9) + "\", not a side");
    }
    effects.push_back(e);
  }
  return effects;
}

std::vector<ParameterRow> StudyReader::Parameters() {
  Statement s = c_.db.Prepare(
      "SELECT id, parameter_index, name, unit FROM parameters WHERE study_id = ? ORDER BY "
      "parameter_index");
  s.Bind(1, c_.study_id);
  std::vector<ParameterRow> rows;
  while (s.Step()) {
    ParameterRow p;
    p.id = s.Int(0);
    p.parameter_index = static_cast<int>(s.Int(1));
    p.name = s.Text(2);
    p.unit = s.Text(3);
    if (p.parameter_index != static_cast<int>(rows.size()))
      throw SqliteError(SQLITE_CORRUPT, c_.db.path() + ": parameters are not numbered 0..n-1");
    rows.push_back(p);
  }
  return rows;
}

std::optional<SampleRecord> StudyReader::LoadSample(int cell_index, int sample_index) {
  const auto cell = c_.cell_id.find(cell_index);
  if (cell == c_.cell_id.end()) return std::nullopt;
  Statement s = c_.db.Prepare(
      "SELECT id, A_r, status, error, lift_off_steps, max_contact_N, w_max_abs_deck, steps, "
      "wall_s FROM samples WHERE cell_id = ? AND sample_index = ?");
  s.Bind(1, cell->second).Bind(2, sample_index);
  if (!s.Step()) return std::nullopt;
  SampleRecord r;
  const std::int64_t id = s.Int(0);
  r.cell_index = cell_index;
  r.sample_index = sample_index;
  r.A_r = s.Double(1);
  r.ok = s.Text(2) == "ok";
  r.error = s.IsNull(3) ? "" : s.Text(3);
  r.lift_off_steps = s.Int(4);
  r.max_contact_N = s.Double(5);
  r.w_max_abs_deck = s.Double(6);
  r.steps = s.Int(7);
  r.wall_s = s.Double(8);
  EnsureOldResults(c_);
  Statement e = c_.db.Prepare("SELECT r.part" + ResultColumnList(c_.effect_count(), "r.") +
                              " FROM sample_results r WHERE r.sample_id = ? ORDER BY r.part");
  e.Bind(1, id);
  const PackedLayout layout(c_.effect_count());
  // Parts in order; a part missing or out of place ends the results (the record is then short,
  // which every user of it checks).
  for (int part = 0; e.Step() && e.Int(0) == part; ++part) {
    for (int ef = layout.First(part); ef < layout.End(part); ++ef) {
      const int col = 1 + 5 * layout.Slot(ef);
      r.daf.push_back(e.Double(col));
      r.dyn_max.push_back(e.Double(col + 1));
      r.dyn_min.push_back(e.Double(col + 2));
      r.sta_max.push_back(e.Double(col + 3));
      r.sta_min.push_back(e.Double(col + 4));
    }
  }
  Statement p = c_.db.Prepare(
      "SELECT sp.value FROM sample_parameters sp JOIN parameters p ON p.id = sp.parameter_id "
      "WHERE sp.sample_id = ? ORDER BY p.parameter_index");
  p.Bind(1, id);
  while (p.Step()) r.parameters.push_back(p.Double(0));
  return r;
}

void StudyReader::ForEachCellSamples(
    const std::function<void(int, const std::vector<StoredSample>&)>& visit,
    std::optional<int> only) {
  // One ordered pass, a row per sample and part of its results: a failed sample has none and
  // comes back as a single row. Every row is checked: an edited file must be refused here, not
  // crash the runner later. One cell's samples are held at a time, handed over when the next
  // cell begins.
  EnsureOldResults(c_);
  Statement s = c_.db.Prepare(
      "SELECT c.cell_index, s.sample_index, s.status, r.part" +
      ResultColumnList(c_.effect_count(), "r.", /*daf_only=*/true) +
      " FROM samples s JOIN cells c ON c.id = s.cell_id LEFT JOIN sample_results r ON "
      "r.sample_id = s.id WHERE c.study_id = ?" +
      (only ? " AND c.cell_index = ?" : "") + " ORDER BY c.cell_index, s.sample_index, r.part");
  s.Bind(1, c_.study_id);
  if (only) s.Bind(2, *only);
  std::vector<StoredSample> cell;  // the current cell's samples
  const std::size_t np = c_.effect_id.size();
  const PackedLayout layout(c_.effect_count());
  std::size_t seen = 0;        // effects with a result in the current sample
  std::int64_t next_part = 0;  // its parts come in order, each once
  auto bad = [&](const std::string& what) {
    throw SqliteError(SQLITE_CORRUPT, c_.db.path() + ": a damaged or edited study file: " + what +
                                          " (bridgemc study verify lists every problem)");
  };
  // The last sample of the current cell complete: every effect's result.
  auto finish_sample = [&](int cell_index) {
    if (cell.empty()) return;
    const StoredSample& last = cell.back();
    if (last.ok && seen != np)
      bad("sample " + std::to_string(last.index) + " of cell " + std::to_string(cell_index) +
          " has " + std::to_string(seen) + " effects' results, not " + std::to_string(np));
  };
  int current_cell = -1;
  while (s.Step()) {
    const int cell_index = static_cast<int>(s.Int(0));
    const auto index = s.Int(1);
    const std::string status = s.Text(2);
    const int budget = c_.CellBudget(cell_index);
    if (cell_index != current_cell || cell.empty() || cell.back().index != index) {
      if (current_cell >= 0) finish_sample(current_cell);
      if (cell_index != current_cell && current_cell >= 0) {
        visit(current_cell, cell);
        cell.clear();
      }
      current_cell = cell_index;
      if (index < 0 || index >= budget)
        bad("cell " + std::to_string(cell_index) + " holds sample index " + std::to_string(index) +
            ", outside 0.." + std::to_string(budget - 1));
      if (status != "ok" && status != "failed")
        bad("sample " + std::to_string(index) + " has status \"" + status + "\"");
      cell.push_back({static_cast<int>(index), status == "ok", {}});
      if (cell.back().ok) cell.back().daf.assign(np, 0.0);
      seen = 0, next_part = 0;
    }
    if (s.IsNull(3)) continue;
    StoredSample& sample = cell.back();
    const std::string at = "sample " + std::to_string(index);
    if (!sample.ok) bad("failed " + at + " has effects' results");
    if (s.Int(3) != next_part || next_part >= layout.parts())
      bad(at + " has a results part " + std::to_string(s.Int(3)) + " out of place");
    // Every slot of the part's DAFs (packed_results.hpp): those past the last effect NULL.
    for (int j = 0; j < layout.per_part(); ++j) {
      const std::size_t p = static_cast<std::size_t>(layout.First(static_cast<int>(next_part)) + j);
      const int col = 4 + layout.Slot(static_cast<int>(p));
      if (p >= np) {
        if (!s.IsNull(col)) bad(at + " has a result past its last effect");
        continue;
      }
      if (s.IsNull(col)) continue;  // not there: counted short when the sample ends
      // A deflection's DAF is a ratio of magnitudes; another effect's may in principle be <= 0
      // (a dynamic response that never reached the static extreme's sign), never non-finite.
      const double daf = s.Double(col);
      if (s.Type(col) != SQLITE_FLOAT || !std::isfinite(daf) ||
          (c_.effect_kind[p] == EffectKind::kDeflection && !(daf > 0)))
        bad(at + " has a DAF of " + s.Text(col) + " for effect " + std::to_string(p));
      sample.daf[p] = daf;
      ++seen;
    }
    ++next_part;
  }
  if (current_cell >= 0) {
    finish_sample(current_cell);
    visit(current_cell, cell);
  }
}

long StudyReader::SamplesDone() {
  Statement s = c_.db.Prepare(
      "SELECT COUNT(*) FROM samples s JOIN cells c ON c.id = s.cell_id WHERE c.study_id = ?");
  s.Bind(1, c_.study_id);
  s.Step();
  return static_cast<long>(s.Int(0));
}

void StudyReader::ForEachStoredSample(const std::function<void(const StoredRows&)>& visit) {
  // One ordered pass over samples LEFT JOIN sample_results (a row per sample and part, a failed
  // sample's single row with NULLs), merged with one over sample_parameters in the same order.
  EnsureOldResults(c_);
  const int ne = c_.effect_count();
  const PackedLayout layout(ne);
  const int parts = layout.parts();
  const bool has_checksum = c_.version >= kChecksumVersion;
  Statement s = c_.db.Prepare(
      "SELECT s.id, c.cell_index, s.sample_index, s.status, s.error, s.steps, typeof(s.A_r), "
      "s.A_r, s.lift_off_steps, s.max_contact_N, s.w_max_abs_deck, s.wall_s, " +
      std::string(has_checksum ? "s.checksum" : "NULL") + ", r.part" + ResultColumnList(ne, "r.") +
      " FROM samples s JOIN cells c ON c.id = s.cell_id LEFT JOIN sample_results r ON "
      "r.sample_id = s.id ORDER BY c.cell_index, s.sample_index, r.part");
  Statement p = c_.db.Prepare(
      "SELECT sp.sample_id, sp.value FROM sample_parameters sp JOIN samples s ON s.id = "
      "sp.sample_id JOIN cells c ON c.id = s.cell_id JOIN parameters p ON p.id = sp.parameter_id "
      "ORDER BY c.cell_index, s.sample_index, p.parameter_index");
  bool p_row = p.Step();
  auto value = [&](int col) { return s.IsNull(col) ? std::nan("") : s.Double(col); };
  StoredRows cur;
  auto finish = [&] {
    if (cur.id < 0) return;
    // Its parameters: the rows of the other pass with its id (they come in the same order).
    while (p_row && p.Int(0) == cur.id) {
      cur.record.parameters.push_back(p.IsNull(1) ? std::nan("") : p.Double(1));
      p_row = p.Step();
    }
    visit(cur);
  };
  while (s.Step()) {
    const std::int64_t id = s.Int(0);
    if (id != cur.id) {
      finish();
      cur = StoredRows{};
      cur.id = id;
      SampleRecord& r = cur.record;
      r.cell_index = static_cast<int>(s.Int(1));
      r.sample_index = static_cast<int>(s.Int(2));
      cur.status = s.Text(3);
      r.ok = cur.status == "ok";
      r.error = s.Text(4);
      r.steps = s.Int(5);
      cur.a_r_type = s.Text(6);
      r.A_r = value(7);
      r.lift_off_steps = s.Int(8);
      r.max_contact_N = value(9);
      r.w_max_abs_deck = value(10);
      r.wall_s = value(11);
      if (!s.IsNull(12)) cur.checksum = s.Int(12);
      if (r.ok) {
        for (auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min})
          v->assign(static_cast<std::size_t>(ne), std::nan(""));
      }
      cur.present.assign(static_cast<std::size_t>(ne), 0);
      cur.part_seen.assign(static_cast<std::size_t>(parts), false);
    }
    if (s.IsNull(13)) continue;
    const std::int64_t part = s.Int(13);
    if (part < 0 || part >= parts || cur.part_seen[static_cast<std::size_t>(part)]) {
      ++cur.misplaced;
      continue;
    }
    cur.part_seen[static_cast<std::size_t>(part)] = true;
    SampleRecord& r = cur.record;
    // Every slot of the part (packed_results.hpp): those past the last effect NULL.
    for (int j = 0; j < layout.per_part(); ++j) {
      const int e = layout.First(static_cast<int>(part)) + j;
      const int col = 14 + 5 * layout.Slot(e);
      int nulls = 0, reals = 0;
      for (int q = 0; q < 5; ++q) {
        nulls += s.Type(col + q) == SQLITE_NULL;
        reals += s.Type(col + q) == SQLITE_FLOAT && std::isfinite(s.Double(col + q));
      }
      if (e >= ne) {
        if (nulls != 5) ++cur.misplaced;
        continue;
      }
      if (nulls == 5) continue;  // not there: counted short
      ++cur.results;
      cur.present[static_cast<std::size_t>(e)] = reals == 5 ? 1 : 2;
      if (reals != 5) ++cur.wrong;
      if (!r.ok) continue;  // a failed sample's results: judged by the caller
      const std::size_t u = static_cast<std::size_t>(e);
      r.daf[u] = s.Double(col), r.dyn_max[u] = s.Double(col + 1), r.dyn_min[u] = s.Double(col + 2);
      r.sta_max[u] = s.Double(col + 3), r.sta_min[u] = s.Double(col + 4);
    }
  }
  finish();
}
}  // namespace bridgemc::storage

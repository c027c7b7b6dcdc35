#include "study_writer.hpp"

#include <chrono>
#include <cmath>

#include "packed_results.hpp"
#include "sample_checksum.hpp"
#include "schema.hpp"

namespace bridgemc::storage {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct StudyWriter::Statements {
  Statement sample, results, parameter;
};

StudyWriter::StudyWriter(StudyContext& context, StudyReader& reader)
    : c_(context), reader_(reader) {}
StudyWriter::~StudyWriter() = default;

void StudyWriter::MarkRunning(long pid, const std::string& host) {
  c_.db
      .Prepare(
          "UPDATE studies SET state = 'running', started_at = ?, runner_pid = ?, runner_host = ?, "
          "last_error = NULL WHERE id = ?")
      .Bind(1, UtcNow())
      .Bind(2, static_cast<std::int64_t>(pid))
      .Bind(3, host)
      .Bind(4, c_.study_id)
      .Run();
}

void StudyWriter::MarkState(StudyState state, const std::string& error) {
  Statement s = c_.db.Prepare(
      "UPDATE studies SET state = ?, finished_at = CASE WHEN ? = 'complete' THEN ? ELSE "
      "finished_at END, "
      "last_error = ? WHERE id = ?");
  const std::string name = StateName(state);
  s.Bind(1, name).Bind(2, name).Bind(3, UtcNow());
  if (error.empty()) {
    s.BindNull(4);
  } else {
    s.Bind(4, error);
  }
  s.Bind(5, c_.study_id).Run();
}

StudyWriter::Statements& StudyWriter::Prepared() {
  if (!statements_) {
    statements_ = std::make_unique<Statements>(Statements{
        c_.db.Prepare("INSERT INTO samples (cell_id, sample_index, A_r, status, error, "
                      "lift_off_steps, max_contact_N, w_max_abs_deck, steps, wall_s, checksum) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (cell_id, "
                      "sample_index) DO NOTHING"),
        c_.db.Prepare(ResultsInsertSql("sample_results", c_.effect_count())),
        c_.db.Prepare(
            "INSERT INTO sample_parameters (sample_id, parameter_id, value) VALUES (?, ?, ?)")});
  }
  return *statements_;
}

void StudyWriter::CommitBatch(const std::vector<SampleRecord>& samples,
                              const std::vector<StopDecision>& stops, const StateChange* change) {
  Transaction tx(c_.db);
  Statements& w = Prepared();
  Statement &ins = w.sample, &res = w.results, &par = w.parameter;
  const std::size_t ne = c_.effect_id.size(), npar = c_.parameter_id.size();
  const PackedLayout layout(c_.effect_count());
  const std::int64_t done_before = c_.samples_done >= 0 ? c_.samples_done : reader_.SamplesDone();
  std::int64_t inserted = 0, deleted = 0;
  for (const SampleRecord& r : samples) {
    const auto cell = c_.cell_id.find(r.cell_index);
    if (cell == c_.cell_id.end() || r.sample_index < 0 ||
        r.sample_index >= c_.CellBudget(r.cell_index) || r.parameters.size() != npar ||
        (r.ok && !r.error.empty()) || (!r.ok && r.error.empty()) ||
        (r.ok && (r.daf.size() != ne || r.dyn_max.size() != ne || r.dyn_min.size() != ne ||
                  r.sta_max.size() != ne || r.sta_min.size() != ne)))
      throw SqliteError(SQLITE_MISUSE, c_.db.path() +
                                           ": refusing a malformed sample record (cell " +
                                           std::to_string(r.cell_index) + ", sample " +
                                           std::to_string(r.sample_index) + ")");
    ins.Bind(1, cell->second)
        .Bind(2, r.sample_index)
        .Bind(3, r.A_r)
        .Bind(4, std::string(r.ok ? "ok" : "failed"));
    if (r.ok) {
      ins.BindNull(5);
    } else {
      ins.Bind(5, r.error);
    }
    ins.Bind(6, static_cast<std::int64_t>(r.lift_off_steps))
        .Bind(7, r.max_contact_N)
        .Bind(8, r.w_max_abs_deck);
    ins.Bind(9, static_cast<std::int64_t>(r.steps)).Bind(10, r.wall_s);
    ins.Bind(11, SampleChecksum(c_.digest, r));  // invariant 10
    ins.Run();
    if (sqlite3_changes(c_.db.handle()) == 0) continue;  // already stored
    ++inserted;
    const std::int64_t id = c_.db.LastInsertId();
    for (std::size_t i = 0; i < npar; ++i)
      par.Bind(1, id).Bind(2, c_.parameter_id[i]).Bind(3, r.parameters[i]).Run();
    if (!r.ok) continue;  // a failed sample has no numbers
    // One row a part (packed_results.hpp); the slots past the last effect stay NULL (Run
    // clears the bindings).
    for (int part = 0; layout.First(part) < layout.effects(); ++part) {
      res.Bind(1, id).Bind(2, static_cast<std::int64_t>(part));
      for (int e = layout.First(part); e < layout.End(part); ++e) {
        const int col = 3 + 5 * layout.Slot(e);
        const std::size_t u = static_cast<std::size_t>(e);
        res.Bind(col, r.daf[u]).Bind(col + 1, r.dyn_max[u]).Bind(col + 2, r.dyn_min[u]);
        res.Bind(col + 3, r.sta_max[u]).Bind(col + 4, r.sta_min[u]);
      }
      res.Run();
    }
  }
  for (const StopDecision& s : stops) {
    const auto found = c_.cell_id.find(s.cell_index);
    if (found == c_.cell_id.end())
      throw SqliteError(SQLITE_MISUSE, c_.db.path() + ": a stop for cell " +
                                           std::to_string(s.cell_index) + ", which is not there");
    const std::int64_t cell = found->second;
    c_.db.Prepare("UPDATE cells SET state = 'stopped', n_used = ? WHERE id = ?")
        .Bind(1, s.n_used)
        .Bind(2, cell)
        .Run();
    c_.db.Prepare("DELETE FROM samples WHERE cell_id = ? AND sample_index >= ?")
        .Bind(1, cell)
        .Bind(2, s.n_used)
        .Run();
    deleted += sqlite3_changes(c_.db.handle());
  }
  // The log's count: kept from the rows this connection inserted and deleted (the run lock makes
  // it the only writer), counted once per connection, not over every sample at every commit.
  const std::int64_t done = done_before + inserted - deleted;
  c_.db.Prepare("INSERT INTO commits (study_id, at_unix, samples_done) VALUES (?, ?, ?)")
      .Bind(1, c_.study_id)
      .Bind(2, UnixNow())
      .Bind(3, done)
      .Run();
  if (change) MarkState(change->state, change->error);
  tx.Commit();
  c_.samples_done = done;
}

void StudyWriter::ReplaceStatistics(const std::vector<StatsRow>& rows,
                                    const std::vector<int>* cells) {
  Transaction tx(c_.db);
  if (cells) {
    Statement del = c_.db.Prepare("DELETE FROM cell_effect_stats WHERE cell_id = ?");
    for (int cell : *cells) del.Bind(1, c_.cell_id.at(cell)).Run();
  } else {
    c_.db
        .Prepare(
            "DELETE FROM cell_effect_stats WHERE cell_id IN (SELECT id FROM cells WHERE study_id "
            "= ?)")
        .Bind(1, c_.study_id)
        .Run();
  }
  std::string columns = "cell_id, effect_id, n", values = "?, ?, ?";
  for (const DafStatisticField& f : kDafStatisticFields) {
    columns += ", ";
    columns += f.name;
    values += ", ?";
  }
  Statement ins =
      c_.db.Prepare("INSERT INTO cell_effect_stats (" + columns + ") VALUES (" + values + ")");
  for (const StatsRow& r : rows) {
    ins.Bind(1, c_.cell_id.at(r.cell_index))
        .Bind(2, c_.effect_id.at(static_cast<std::size_t>(r.effect_index)))
        .Bind(3, static_cast<std::int64_t>(r.n));
    int column = 4;
    for (const DafStatisticField& f : kDafStatisticFields) {
      const double v = r.*f.value;
      if (std::isfinite(v)) {
        ins.Bind(column++, v);
      } else {
        ins.BindNull(column++);  // daf_statistics_fields.hpp, invariant 2
      }
    }
    ins.Run();
  }
  tx.Commit();
}
}  // namespace bridgemc::storage

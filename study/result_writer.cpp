#include "result_writer.hpp"

#include <algorithm>
#include <chrono>

#include "cell_statistics.hpp"

namespace bridgemc::study {

ResultWriter::ResultWriter(storage::StudyStore& store, const WriterConfig& config,
                           std::vector<CellStopper> stoppers,
                           std::function<void(long, long)> on_tick)
    : store_(store),
      config_(config),
      stoppers_(std::move(stoppers)),
      n_used_(new std::atomic<int>[stoppers_.size()]),
      on_tick_(std::move(on_tick)),
      capacity_(std::max<std::size_t>(
          kQueueCapacity, 2 * static_cast<std::size_t>(std::max(1, config.batch_samples)))) {
  for (std::size_t c = 0; c < stoppers_.size(); ++c) n_used_[c].store(stoppers_[c].n_used());
  closed_.assign(stoppers_.size(), 0);
  written_.assign(stoppers_.size(), 0);
  for (std::size_t c = 0; c < stoppers_.size(); ++c)
    closed_[c] = stoppers_[c].stopped() || stoppers_[c].prefix() >= stoppers_[c].budget();
}

ResultWriter::~ResultWriter() {
  if (thread_.joinable()) Finish();
}

void ResultWriter::Start() {
  thread_ = std::thread([this] { Loop(); });
}

bool ResultWriter::Needed(int cell, int index) const {
  const int n = n_used_[cell].load(std::memory_order_relaxed);
  return n < 0 || index < n;
}

void ResultWriter::Submit(storage::SampleRecord record) {
  bool wake = false;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // The writer notifies after each swap; the timeout covers a failure set meanwhile.
    while (queue_.size() >= capacity_ && !failed_ && !finishing_)
      space_cv_.wait_for(lock, std::chrono::milliseconds(50));
    if (failed_) return;
    queue_.push_back(std::move(record));
    wake = static_cast<int>(queue_.size()) >= config_.batch_samples;
  }
  ++submitted_;
  if (wake) cv_.notify_one();
}

void ResultWriter::Finish(const storage::StudyWriter::StateChange* change) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finishing_ = true;
    if (change) change_ = *change;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void ResultWriter::Loop() {
  using clock = std::chrono::steady_clock;
  auto last_commit = clock::now();
  const auto period = std::chrono::duration<double>(config_.batch_seconds);
  std::vector<storage::SampleRecord> batch;
  bool changed = false;
  for (;;) {
    bool finishing;
    std::optional<storage::StudyWriter::StateChange> change;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(200), [&] {
        return finishing_ || static_cast<int>(queue_.size()) >= config_.batch_samples;
      });
      finishing = finishing_;
      if (finishing && !changed) change = change_;
      const bool due = clock::now() - last_commit >= period;
      if (finishing || due || static_cast<int>(queue_.size()) >= config_.batch_samples)
        batch.swap(queue_);
    }
    space_cv_.notify_all();
    if ((!batch.empty() || change) && !failed_) {
      CommitPending(&batch, change ? &*change : nullptr);
      changed = changed || change.has_value();
      last_commit = clock::now();
    }
    batch.clear();
    if (on_tick_) {
      long spared = 0;
      for (const CellStopper& s : stoppers_) spared += s.budget() - s.Expected();
      on_tick_(submitted_.load(), spared);
    }
    if (finishing) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.empty() || failed_) return;
    }
  }
}

void ResultWriter::CommitPending(std::vector<storage::SampleRecord>* batch,
                                 const storage::StudyWriter::StateChange* change) {
  // Stopping decisions first, on the samples in hand; then keep only what a cell still uses.
  std::vector<storage::StopDecision> stops;
  for (const auto& r : *batch) {
    // A record is checked before anything indexes by it: a producer (a thread here, another
    // machine later) that sends a cell or an index that does not exist fails the study cleanly.
    if (r.cell_index < 0 || r.cell_index >= static_cast<int>(stoppers_.size()) ||
        r.sample_index < 0) {
      error_ = "a malformed sample record (cell " + std::to_string(r.cell_index) + ", sample " +
               std::to_string(r.sample_index) + ") was refused";
      failed_ = true;
      return;
    }
  }
  for (const auto& r : *batch) {
    CellStopper& s = stoppers_[r.cell_index];
    if (s.Add(r.sample_index, r.ok, r.daf)) stops.push_back({r.cell_index, s.n_used()});
  }
  std::vector<storage::SampleRecord> kept;
  kept.reserve(batch->size());
  std::vector<int> touched;
  for (auto& r : *batch) {
    if (touched.empty() || touched.back() != r.cell_index) touched.push_back(r.cell_index);
    if (stoppers_[r.cell_index].Needs(r.sample_index)) kept.push_back(std::move(r));
  }
  try {
    store_.writer().CommitBatch(kept, stops, change);
  } catch (const storage::SqliteError& e) {
    storage_condition_ = e.disk_full() || e.read_only() || e.io_error();
    error_ = e.what();
    failed_ = true;
    return;
  } catch (const std::exception& e) {
    // Nothing may escape the writer thread (it would terminate the program mid-transaction):
    // anything else is a failure of the study file too.
    error_ = e.what();
    failed_ = true;
    return;
  }
  for (const auto& s : stops) n_used_[s.cell_index].store(s.n_used);
  WriteClosedCells(touched);
}

void ResultWriter::WriteClosedCells(const std::vector<int>& touched) {
  std::vector<int> closing;
  for (int c : touched) {
    const CellStopper& s = stoppers_[c];
    if (closed_[c] || !(s.stopped() || s.prefix() >= s.budget())) continue;
    closed_[c] = 1;
    if (std::find(closing.begin(), closing.end(), c) == closing.end()) closing.push_back(c);
  }
  if (closing.empty()) return;
  std::sort(closing.begin(), closing.end());
  try {
    store_.writer().ReplaceStatistics(ComputeStatistics(store_, &closing), &closing);
  } catch (const storage::SqliteError& e) {
    storage_condition_ = e.disk_full() || e.read_only() || e.io_error();
    error_ = e.what();
    failed_ = true;
    return;
  }
  for (int c : closing) written_[c] = 1;
}

std::vector<int> ResultWriter::cells_with_statistics() const {
  std::vector<int> cells;
  for (std::size_t c = 0; c < written_.size(); ++c)
    if (written_[c]) cells.push_back(static_cast<int>(c));
  return cells;
}

}  // namespace bridgemc::study

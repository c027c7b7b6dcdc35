#include "bench/writer_bench.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "record_gate.hpp"
#include "result_writer.hpp"
#include "study_store.hpp"
#include "wire_format.hpp"

namespace bridgemc::study {

namespace {

// Record i of the synthetic producer.
storage::SampleRecord SyntheticRecord(long i, int cells, int effects) {
  storage::SampleRecord r;
  r.cell_index = static_cast<int>(i % cells);
  r.sample_index = static_cast<int>(i / cells);
  r.ok = true;
  r.A_r = 1e-5;
  r.steps = 3000;
  const double v = 1.0 + 1e-6 * static_cast<double>(i % 100000);
  r.daf.assign(effects, v);
  r.dyn_max.assign(effects, 2 * v);
  r.dyn_min.assign(effects, -v);
  r.sta_max.assign(effects, 2.0);
  r.sta_min.assign(effects, -1.0);
  return r;
}

// A worker rank's side of --wire: encodes the records of its work, as a worker does, into
// messages of kMessageRecords, handed over through a bounded queue (the network's place).
class WireProducer {
 public:
  static constexpr long kMessageRecords = 64;
  WireProducer(long samples, int cells, int effects) {
    thread_ = std::thread([=, this] {
      std::vector<storage::SampleRecord> records;
      for (long i = 0; i < samples; ++i) {
        records.push_back(SyntheticRecord(i, cells, effects));
        if (static_cast<long>(records.size()) == kMessageRecords || i + 1 == samples) {
          wire::Bytes m = wire::EncodeRecords(records);
          records.clear();
          std::unique_lock<std::mutex> lock(mutex_);
          cv_.wait(lock, [&] { return queue_.size() < 64; });
          queue_.push_back(std::move(m));
          cv_.notify_all();
        }
      }
    });
  }
  ~WireProducer() { thread_.join(); }
  wire::Bytes Next() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return !queue_.empty(); });
    wire::Bytes m = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return m;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<wire::Bytes> queue_;
  std::thread thread_;
};

}  // namespace

WriterBenchResult MeasureWriter(const WriterBenchOptions& options) {
  const int effects = options.effects, writer_batch = options.writer_batch;
  const long samples = options.samples;
  const bool wire_format = options.wire;
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("bridgemc-writer-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string db = (dir / "writer.sqlite").string();
  const int cells = 20;
  const long per_cell = (samples + cells - 1) / cells;
  storage::NewStudy study;
  study.name = "writer benchmark";
  study.config_json = "{}";
  study.program_version = "writer benchmark";  // a throwaway file
  for (int c = 0; c < cells; ++c) {
    storage::CellRow row;
    row.cell_index = c;
    row.road_class = "C";
    row.speed_kmh = 60 + 5 * c;
    row.load_path = "case 1";
    row.samples_budget = static_cast<int>(per_cell);
    study.cells.push_back(row);
  }
  for (int e = 0; e < effects; ++e) {
    storage::EffectRow row;
    row.effect_index = e;
    row.label = "E" + std::to_string(e);
    row.x = 1.0 + e, row.y = 0.5;
    study.effects.push_back(row);
  }
  double seconds = 0;
  long committed = 0;
  {
    auto store = storage::StudyStore::Create(db, study);
    store->writer().MarkRunning(static_cast<std::int64_t>(::getpid()), "bench");
    WriterConfig config;
    config.batch_samples = writer_batch;
    std::vector<CellStopper> stoppers;
    for (int c = 0; c < cells; ++c)
      stoppers.emplace_back(StoppingRule{}, static_cast<int>(per_cell), effects);
    ResultWriter writer(*store, config, std::move(stoppers), [](long, long) {});
    writer.Start();
    const auto t0 = std::chrono::steady_clock::now();
    const long total = per_cell * cells;
    if (wire_format) {
      // Rank 0's serving thread: each message decoded, every record through the gate, then
      // to the writer (cluster_runner.cpp's Dispatcher).
      RecordGate gate(cells, effects, 0);
      for (long i = 0; i < total; ++i)
        gate.Handed(1, {static_cast<int>(i % cells), {static_cast<int>(i / cells)}});
      WireProducer producer(total, cells, effects);
      std::vector<storage::SampleRecord> records;
      std::string why;
      for (long received = 0; received < total; received += static_cast<long>(records.size())) {
        const wire::Bytes m = producer.Next();
        if (!wire::DecodeRecords(m.data(), m.size(), &records, &why)) throw std::runtime_error(why);
        for (const auto& r : records)
          if (!gate.Accept(1, r, &why)) throw std::runtime_error(why);
        for (auto& r : records) writer.Submit(std::move(r));
      }
    } else {
      for (long i = 0; i < total; ++i) writer.Submit(SyntheticRecord(i, cells, effects));
    }
    writer.Finish();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (writer.failed()) throw std::runtime_error("the writer failed: " + writer.error());
    committed = store->reader().SamplesDone();
  }
  const double bytes = static_cast<double>(fs::file_size(db));
  std::error_code ec;
  fs::remove_all(dir, ec);
  return {committed, seconds, bytes};
}

}  // namespace bridgemc::study

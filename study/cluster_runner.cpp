#include "cluster_runner.hpp"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <list>
#include <mutex>
#include <thread>

#include "bridgemc/config_error.hpp"
#include "bridgemc/json_reader.hpp"
#include "interrupt.hpp"
#include "progress_display.hpp"
#include "record_gate.hpp"
#include "result_writer.hpp"
#include "sample_worker.hpp"
#include "wire_format.hpp"

namespace bridgemc::study {

namespace {

using Clock = std::chrono::steady_clock;
using wire::Bytes;
using wire::Type;

MpiWorld* g_world = nullptr;

// How long rank 0 waits for its workers' Done after it stopped them, before it aborts the job.
constexpr double kDrainSeconds = 2.0;
// A worker sends its finished records once it holds this many, or after kFlushSeconds.
constexpr std::size_t kFlushRecords = 64;
constexpr double kFlushSeconds = 0.02;
// Rank 0's serving loop, when no message waits, sleeps this long before it probes again: a
// worker asks for more while it still holds work, so a millisecond's answer costs no time, and
// every wake-up is a system call (measured: sleeping 0.2 ms took 85 % of a core in each serving
// thread, most of it the kernel's).
constexpr auto kIdleSleep = std::chrono::milliseconds(1);
// A worker's serving thread sleeps until one of its threads finishes an item, or this long:
// shortly while an answer from rank 0 is due, longer while only a Stop could come.
constexpr auto kAnswerPoll = std::chrono::microseconds(500);
constexpr auto kStopPoll = std::chrono::milliseconds(10);

std::string MpiErrorText(int rc) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  return std::string(text, static_cast<std::size_t>(len));
}

// A message received, whole.
struct Message {
  int from = -1;
  Type type = Type::kSetup;
  Bytes bytes;
};

// Receives one message if there is one (from `source`, or any rank); false when none is waiting.
// A message whose header disagrees with its tag, or an MPI error, is `*error`.
bool TryReceive(int source, Message* m, std::string* error, bool wait = false) {
  MPI_Status st;
  int flag = 0;
  int rc = wait ? MPI_Probe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &st)
                : MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (wait) flag = 1;
  if (rc != MPI_SUCCESS) {
    *error = "MPI: " + MpiErrorText(rc);
    return false;
  }
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  m->from = st.MPI_SOURCE;
  m->bytes.resize(static_cast<std::size_t>(std::max(count, 0)));
  rc = MPI_Recv(m->bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                MPI_STATUS_IGNORE);
  if (rc != MPI_SUCCESS) {
    *error = "MPI: " + MpiErrorText(rc);
    return false;
  }
  std::string why;
  if (!wire::PeekType(m->bytes.data(), m->bytes.size(), &m->type, &why)) {
    *error = "rank " + std::to_string(m->from) + " sent a malformed message: " + why;
    return false;
  }
  if (static_cast<int>(m->type) != st.MPI_TAG) {
    *error = "rank " + std::to_string(m->from) + " sent a " + wire::TypeName(m->type) +
             " message under another tag";
    return false;
  }
  return true;
}

// Sends without waiting (rank 0 never blocks on a worker): each buffer lives until its send is
// complete.
class Outbox {
 public:
  bool Send(Bytes bytes, int to, Type type, std::string* error) {
    pending_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    Pending& p = pending_.back();
    const int rc = MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, to,
                             static_cast<int>(type), MPI_COMM_WORLD, &p.request);
    if (rc != MPI_SUCCESS) {
      *error = "MPI: " + MpiErrorText(rc);
      pending_.pop_back();
      return false;
    }
    return true;
  }
  // Releases the buffers of completed sends.
  void Poll() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }
  bool empty() const { return pending_.empty(); }

 private:
  struct Pending {
    Bytes bytes;
    MPI_Request request;
  };
  std::list<Pending> pending_;
};

bool SendBlocking(const Bytes& bytes, int to, Type type, std::string* error) {
  const int rc = MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to,
                          static_cast<int>(type), MPI_COMM_WORLD);
  if (rc != MPI_SUCCESS) {
    *error = "MPI: " + MpiErrorText(rc);
    return false;
  }
  return true;
}

int ParameterCount(const StudyConfig& config) {
  return static_cast<int>(
      StoredParameters(config.vehicle_parameters, config.TrafficVehicleCount()).size());
}

// Rank 0's side of the workers: their state, the work handed out, the records taken in.
class Dispatcher {
 public:
  Dispatcher(MpiWorld& world, const StudyPlan& plan, int parameters, RunParts& parts)
      : world_(world),
        plan_(plan),
        parts_(parts),
        writer_(parts.writer),
        gate_(static_cast<int>(plan.cells().size()),
              static_cast<int>(plan.runner().config().effects.size()), parameters),
        parameters_(parameters),
        workers_(static_cast<std::size_t>(world.size())) {}

  // Sends the study to every worker.
  bool Setup(const wire::Setup& setup) {
    const Bytes bytes = wire::Encode(setup);
    world_.set_workers_engaged();
    for (int r = 1; r < world_.size(); ++r)
      if (!outbox_.Send(bytes, r, Type::kSetup, &fault_)) return false;
    return true;
  }

  // Serves until every worker has sent all its work back, or a signal, a storage error or a
  // fault ends the run.
  void Serve() {
    int active = world_.size() - 1;
    Message m;
    while (active > 0 && fault_.empty() && PendingSignal() == 0 && !writer_.failed()) {
      outbox_.Poll();
      if (!TryReceive(MPI_ANY_SOURCE, &m, &fault_)) {
        if (fault_.empty()) std::this_thread::sleep_for(kIdleSleep);
        continue;
      }
      Worker& w = workers_[m.from];
      if (m.from == 0 || w.done) {
        fault_ = "rank " + std::to_string(m.from) + " sent a " + wire::TypeName(m.type) +
                 " message after it had ended";
        break;
      }
      Handle(m, w);
      if (w.done) --active;
    }
  }

  // Stops the workers that have not ended and waits (up to kDrainSeconds) for each one's Done,
  // dropping whatever else they still send. False if some did not answer.
  bool Drain() {
    for (int r = 1; r < world_.size(); ++r) {
      std::string ignored;
      if (!workers_[r].done) outbox_.Send(wire::EncodeEmpty(Type::kStop), r, Type::kStop, &ignored);
    }
    const auto deadline = Clock::now() + std::chrono::duration<double>(kDrainSeconds);
    auto open = [&] {
      for (int r = 1; r < world_.size(); ++r)
        if (!workers_[r].done) return true;
      return false;
    };
    Message m;
    while (open() && Clock::now() < deadline) {
      outbox_.Poll();
      std::string error;
      if (!TryReceive(MPI_ANY_SOURCE, &m, &error)) {
        if (!error.empty()) return false;
        std::this_thread::sleep_for(kIdleSleep);
        continue;
      }
      // A worker answers a Stop with Done; one whose Ready said it cannot run sends nothing
      // more; anything else is dropped.
      if (m.type == Type::kDone) workers_[m.from].done = true;
      wire::Ready r;
      if (m.type == Type::kReady && wire::Decode(m.bytes.data(), m.bytes.size(), &r, &error) &&
          !r.error.empty())
        workers_[m.from].done = true;
    }
    // Sends still pending (a Stop to a rank that is gone) would keep MPI_Finalize waiting.
    for (int i = 0; i < 100 && !outbox_.empty(); ++i) {
      outbox_.Poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return !open() && outbox_.empty();
  }

  const std::string& fault() const { return fault_; }
  long received() const { return received_; }

 private:
  struct Worker {
    bool ready = false, done = false;
    long records = 0;  // accepted
  };

  void Fault(int rank, const std::string& what) {
    if (fault_.empty()) fault_ = "rank " + std::to_string(rank) + ": " + what;
  }

  void Handle(const Message& m, Worker& w) {
    const unsigned char* data = m.bytes.data();
    const std::size_t size = m.bytes.size();
    std::string why;
    if (m.type != Type::kReady && !w.ready)
      return Fault(m.from, std::string("a ") + wire::TypeName(m.type) + " message before Ready");
    switch (m.type) {
      case Type::kReady: {
        wire::Ready r;
        if (!wire::Decode(data, size, &r, &why)) return Fault(m.from, why);
        if (!r.error.empty()) {
          w.done = true;  // it sends nothing more
          return Fault(m.from, "cannot run this study: " + r.error);
        }
        if (r.build != wire::BuildId())
          return Fault(m.from, "another build (" + r.build + ", rank 0 is " + wire::BuildId() +
                                   "): its numbers could differ in the last bits");
        const int cells = static_cast<int>(plan_.cells().size());
        const int effects = static_cast<int>(plan_.runner().config().effects.size());
        if (r.cells != cells || r.effects != effects || r.parameters != parameters_)
          return Fault(m.from, "planned " + std::to_string(r.cells) + " cells, " +
                                   std::to_string(r.effects) + " effects and " +
                                   std::to_string(r.parameters) + " parameters; rank 0 " +
                                   std::to_string(cells) + ", " + std::to_string(effects) +
                                   " and " + std::to_string(parameters_));
        w.ready = true;
        return;
      }
      case Type::kRequest: {
        wire::Request q;
        if (!wire::Decode(data, size, &q, &why)) return Fault(m.from, why);
        wire::Work work;
        WorkItem item;
        while (static_cast<int>(work.items.size()) < q.items &&
               parts_.work.Next(parts_.needed, &item)) {
          gate_.Handed(m.from, item);
          work.items.push_back(item);
        }
        outbox_.Send(wire::Encode(work), m.from, Type::kWork, &fault_);
        return;
      }
      case Type::kRecords: {
        std::vector<storage::SampleRecord> records;
        if (!wire::DecodeRecords(data, size, &records, &why)) return Fault(m.from, why);
        // Every record of the message is checked before any is written.
        for (const auto& r : records)
          if (!gate_.Accept(m.from, r, &why)) return Fault(m.from, why);
        for (auto& r : records) writer_.Submit(std::move(r));
        w.records += static_cast<long>(records.size());
        received_ += static_cast<long>(records.size());
        return;
      }
      case Type::kDone: {
        wire::Done d;
        if (!wire::Decode(data, size, &d, &why)) return Fault(m.from, why);
        if (d.records != w.records)
          return Fault(m.from, "says it sent " + std::to_string(d.records) +
                                   " records; rank 0 took " + std::to_string(w.records));
        if (const long out = gate_.OutAt(m.from); out != 0)
          return Fault(m.from,
                       "ended with " + std::to_string(out) + " samples of its work not sent back");
        w.done = true;
        return;
      }
      default:
        return Fault(m.from, std::string("a ") + wire::TypeName(m.type) +
                                 " message, which only rank 0 sends");
    }
  }

  MpiWorld& world_;
  const StudyPlan& plan_;
  RunParts& parts_;  // the work left and its writer
  ResultWriter& writer_;
  RecordGate gate_;
  int parameters_;
  std::vector<Worker> workers_;
  Outbox outbox_;
  std::string fault_;
  long received_ = 0;
};

// A worker's work in hand and its finished records, shared by its serving thread (the MPI
// calls) and its compute threads.
class WorkerState {
 public:
  // Compute threads: the next item, false once there is none and no more will come.
  bool Take(WorkItem* item) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return !items_.empty() || no_more_ || stop_; });
    if (stop_ || items_.empty()) return false;
    *item = std::move(items_.front());
    items_.pop_front();
    ++busy_;
    return true;
  }
  void Finished(std::vector<storage::SampleRecord>* records) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& r : *records) outbox_.push_back(std::move(r));
      --busy_;
      ++finished_;
    }
    event_cv_.notify_one();
  }
  // The serving thread: sleeps until an item is finished, or `timeout`.
  void Wait(std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const long seen = finished_;
    event_cv_.wait_for(lock, timeout, [&] { return finished_ != seen; });
  }
  void Add(std::vector<WorkItem> items) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (items.empty()) no_more_ = true;
      for (auto& i : items) items_.push_back(std::move(i));
    }
    cv_.notify_all();
  }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
  }
  std::size_t queued() {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }
  // The finished records, taken out.
  std::vector<storage::SampleRecord> TakeRecords() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(outbox_);
  }
  std::size_t records() {
    std::lock_guard<std::mutex> lock(mutex_);
    return outbox_.size();
  }
  // No item left, none coming, none running, every record taken.
  bool Drained() {
    std::lock_guard<std::mutex> lock(mutex_);
    return no_more_ && items_.empty() && busy_ == 0 && outbox_.empty();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;        // for the compute threads: work, or the end
  std::condition_variable event_cv_;  // for the serving thread: an item finished
  std::deque<WorkItem> items_;
  std::vector<storage::SampleRecord> outbox_;
  int busy_ = 0;
  long finished_ = 0;
  bool no_more_ = false, stop_ = false;
};

// A worker's serving thread: its exchange with rank 0, as stages (ask before running dry, send
// what is finished, take what comes), until its work is done, rank 0 stops it, or a signal.
class WorkerLink {
 public:
  WorkerLink(WorkerState& state, int threads, int cells)
      : state_(state),
        low_water_(static_cast<std::size_t>(threads)),
        ask_(2 * threads),
        cells_(cells) {}

  void Serve() {
    while (error_.empty()) {
      if (PendingSignal() != 0) {
        stopped_ = true;
        break;
      }
      if (!AskIfLow() || !FlushIfDue()) break;
      if (Receive()) continue;
      if (!error_.empty() || stopped_ || state_.Drained()) break;
      state_.Wait(asked_ ? std::chrono::microseconds(kAnswerPoll)
                         : std::chrono::microseconds(kStopPoll));
    }
    if (!stopped_ && error_.empty()) Flush();
    state_.Stop();
    // Done, also after a Stop (rank 0 drains until every worker has said it).
    std::string ignored;
    SendBlocking(wire::Encode(wire::Done{sent_}), 0, Type::kDone,
                 error_.empty() ? &error_ : &ignored);
  }
  const std::string& error() const { return error_; }
  bool stopped() const { return stopped_; }

 private:
  // Asks for more while this many items are still in hand: each thread has one to go on with
  // while the answer travels.
  bool AskIfLow() {
    if (asked_ || no_more_ || state_.queued() >= low_water_) return true;
    if (!SendBlocking(wire::Encode(wire::Request{ask_}), 0, Type::kRequest, &error_)) return false;
    asked_ = true;
    return true;
  }
  bool FlushIfDue() {
    if (state_.records() >= kFlushRecords ||
        Clock::now() - last_flush_ > std::chrono::duration<double>(kFlushSeconds))
      return Flush();
    return true;
  }
  bool Flush() {
    std::vector<storage::SampleRecord> records = state_.TakeRecords();
    last_flush_ = Clock::now();
    if (records.empty()) return true;
    sent_ += static_cast<long>(records.size());
    return SendBlocking(wire::EncodeRecords(records), 0, Type::kRecords, &error_);
  }
  // Takes one message from rank 0 if one waits: work (none: the end), or a Stop.
  bool Receive() {
    if (!TryReceive(0, &m_, &error_)) return false;
    if (m_.type == Type::kStop) {
      stopped_ = true;
      return false;
    }
    wire::Work w;
    if (m_.type != Type::kWork) {
      error_ = std::string("rank 0 sent a ") + wire::TypeName(m_.type) + " message";
      return false;
    }
    if (!wire::Decode(m_.bytes.data(), m_.bytes.size(), &w, &error_)) return false;
    for (const WorkItem& item : w.items) {
      if (item.cell < 0 || item.cell >= cells_) {
        error_ = "rank 0 sent work for cell " + std::to_string(item.cell);
        return false;
      }
    }
    no_more_ = w.items.empty();
    asked_ = false;
    state_.Add(std::move(w.items));
    return true;
  }

  WorkerState& state_;
  const std::size_t low_water_;
  const int ask_;
  const int cells_;
  Message m_;
  std::string error_;
  bool asked_ = false, no_more_ = false, stopped_ = false;
  long sent_ = 0;
  Clock::time_point last_flush_ = Clock::now();
};

}  // namespace

MpiWorld::MpiWorld(int* argc, char*** argv) {
  g_world = this;
  launcher_ranks_ = LauncherRanks();
  if (launcher_ranks_ <= 1) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  // Errors come back as codes and end the run as a fault, not as MPI's own abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ <= 1) {
    MPI_Finalize();
    size_ = 1;
  }
}

MpiWorld::~MpiWorld() {
  if (active()) MPI_Finalize();
  g_world = nullptr;
}

void MpiWorld::Abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

MpiWorld* MpiWorld::Get() { return g_world; }

void DismissWorkers(MpiWorld& world) {
  if (!world.active() || world.rank() != 0 || world.workers_engaged()) return;
  world.set_workers_engaged();
  const Bytes quit = wire::EncodeEmpty(Type::kQuit);
  std::string error;
  for (int r = 1; r < world.size(); ++r) SendBlocking(quit, r, Type::kQuit, &error);
}

RunReport RunStudyOnRanks(MpiWorld& world, storage::StudyStore& store, const StudyConfig& config,
                          const StudyPlan& plan, const RunOptions& options) {
  SignalGuard signals;
  RunParts parts(store, config, plan, options);
  const int batch = std::clamp(options.batch, 1, kMaxBatch);
  ResultWriter& writer = parts.writer;
  Dispatcher dispatcher(world, plan, ParameterCount(config), parts);
  wire::Setup setup;
  setup.program_version = BRIDGEMC_VERSION;
  setup.config_json = store.reader().Study().config_json;
  setup.batch = batch;

  const auto start = Clock::now();
  std::atomic<bool> faulted{false};  // the compute threads read this, not the fault's text
  std::atomic<int> computing{options.threads};
  RunReport report;
  // Thread 0 (the one that initialised MPI) serves the workers, then ends the run; the others
  // compute. After a signal it ends the run at once, while the compute threads finish their
  // batches (their records are not written: the writer has finished): mpirun sends SIGKILL one
  // second after SIGTERM, and the file must say "interrupted" by then.
#pragma omp parallel num_threads(options.threads + 1)
  {
    if (omp_get_thread_num() == 0) {
      if (dispatcher.Setup(setup)) dispatcher.Serve();
      if (!dispatcher.fault().empty()) faulted = true;
      // A run that ended well has its last batches from rank 0's own threads still to come.
      while (computing > 0 && PendingSignal() == 0 && !faulted && !writer.failed())
        std::this_thread::sleep_for(kIdleSleep);
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      // Stopped by a signal: the last commit marks the study interrupted too (one fsync within
      // mpirun's second, not two); ConcludeRun marks it again, the same.
      const int sig = PendingSignal();
      const storage::StudyWriter::StateChange interrupted{storage::StudyState::kInterrupted,
                                                          SignalReason(sig)};
      writer.Finish(sig != 0 && dispatcher.fault().empty() ? &interrupted : nullptr);
      parts.progress.Finish(writer.submitted());
      report = ConcludeRun(store, writer, parts.remaining.done_before, wall, dispatcher.fault(),
                           options.resume_command,
                           "on " + std::to_string(world.size()) + " ranks, " +
                               std::to_string(options.threads) + " compute thread" +
                               (options.threads == 1 ? "" : "s") + " on rank 0");
      faulted = true;  // whatever the compute threads still make is not written
    } else {
      Compute(config, plan, options, parts, [&] { return PendingSignal() != 0 || faulted; });
      --computing;
    }
  }
  // The file is final; now the workers. Those still running are stopped; one that does not
  // answer (gone, or stuck) leaves no way to end MPI cleanly.
  if (!dispatcher.Drain()) {
    std::fprintf(stderr,
                 "bridgemc study: %s\nbridgemc study: a worker rank did not answer; "
                 "ending the job\n",
                 report.message.c_str());
    world.Abort(ExitCodeOf(report.outcome == Outcome::kInterrupted ? Outcome::kInterrupted
                                                                   : Outcome::kWorkerFault));
  }
  return report;
}

WorkerResult ServeAsWorker(MpiWorld& world, int threads) {
  WorkerResult result;
  std::string error;
  auto failed = [&](const std::string& what) {
    result.outcome = WorkerResult::kFailed;
    result.message = "rank " + std::to_string(world.rank()) + ": " + what;
    return result;
  };
  Message m;
  if (!TryReceive(0, &m, &error, true)) return failed(error);
  if (m.type == Type::kQuit) {
    result.outcome = WorkerResult::kDismissed;
    return result;
  }
  wire::Setup setup;
  if (!wire::Decode(m.bytes.data(), m.bytes.size(), &setup, &error)) return failed(error);

  // The plan, from the configuration rank 0 stored: the same cells, crossings and draws.
  wire::Ready ready;
  ready.program_version = BRIDGEMC_VERSION;
  ready.build = wire::BuildId();
  ready.threads = threads;
  std::unique_ptr<StudyConfig> config;
  std::unique_ptr<StudyPlan> plan;
  try {
    if (setup.program_version != BRIDGEMC_VERSION)
      throw ConfigError("rank 0 runs bridgemc " + setup.program_version + ", this rank " +
                        BRIDGEMC_VERSION);
    config = std::make_unique<StudyConfig>(
        ParseStoredStudyConfig(setup.config_json, "the configuration from rank 0"));
    plan = std::make_unique<StudyPlan>(*config);
    RequireMemory(PlannedMemoryBytes(config->base, threads, 0), "--threads");
    ready.cells = static_cast<int>(plan->cells().size());
    ready.effects = static_cast<int>(plan->runner().config().effects.size());
    ready.parameters = ParameterCount(*config);
  } catch (const std::exception& e) {
    ready.error = e.what();
  }
  if (!SendBlocking(wire::Encode(ready), 0, Type::kReady, &error)) return failed(error);
  if (!ready.error.empty()) return failed(ready.error);

  SignalGuard signals;
  WorkerState state;
  WorkerLink link(state, threads, static_cast<int>(plan->cells().size()));
#pragma omp parallel num_threads(threads + 1)
  {
    if (omp_get_thread_num() == 0) {
      link.Serve();
    } else {
      SampleWorker worker(*config, *plan, setup.batch);
      WorkItem item;
      std::vector<storage::SampleRecord> records;
      while (state.Take(&item)) {
        records.clear();
        worker.Run(item, &records);
        state.Finished(&records);
      }
    }
  }
  error = link.error();
  if (!error.empty()) return failed(error);
  if (link.stopped()) result.outcome = WorkerResult::kStopped;
  return result;
}

}  // namespace bridgemc::study

// A worker rank that misbehaves, for the MPI fault tests (test_mpi.cpp): started beside a real
// rank 0 (`mpirun -np 1 bridgemc study run ... : -np 1 bridgemc_rogue_worker MODE`), it speaks
// the wire format (wire_format.hpp) by hand. It builds the study's plan and sends genuine
// records of its first `honest` work items, then does what MODE says:
//   duplicate   a message with one sample twice          wrong_size  a record one effect short
//   foreign     a sample it was not given                bad_cell    a cell that does not exist
//   nan         a successful record with a NaN           garbage     bytes that are no message
//   build       a Ready that names another build (before any work)
// Rank 0 must refuse it, write nothing of it, and end the study interrupted; the samples it
// committed before stay valid.
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "bridgemc/json_reader.hpp"
#include "sample_worker.hpp"
#include "wire_format.hpp"

using namespace bridgemc;
using namespace bridgemc::study;

namespace {

wire::Bytes Receive(int* tag) {
  MPI_Status st;
  MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  wire::Bytes b(static_cast<std::size_t>(n));
  MPI_Recv(b.data(), n, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  *tag = st.MPI_TAG;
  return b;
}

void Send(const wire::Bytes& b, wire::Type type) {
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, static_cast<int>(type),
           MPI_COMM_WORLD);
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  const std::string mode = argc > 1 ? argv[1] : "duplicate";
  const int honest = argc > 2 ? std::atoi(argv[2]) : 4;
  int tag = 0;
  const wire::Bytes setup_bytes = Receive(&tag);
  wire::Setup setup;
  std::string error;
  if (tag != static_cast<int>(wire::Type::kSetup) ||
      !wire::Decode(setup_bytes.data(), setup_bytes.size(), &setup, &error)) {
    MPI_Finalize();
    return 0;  // a Quit: rank 0 refused the study
  }
  const StudyConfig config = ParseStudyConfig(ParseJsonText(setup.config_json, "setup"));
  const StudyPlan plan(config);
  wire::Ready ready;
  ready.program_version = setup.program_version;
  ready.build = mode == "build" ? wire::BuildId() + " (another)" : wire::BuildId();
  ready.cells = static_cast<int>(plan.cells().size());
  ready.effects = static_cast<int>(plan.runner().config().effects.size());
  ready.parameters = 0;
  Send(wire::Encode(ready), wire::Type::kReady);

  SampleWorker worker(config, plan, setup.batch);
  long sent = 0;
  bool stopped = false;
  for (int round = 0;; ++round) {
    Send(wire::Encode(wire::Request{1}), wire::Type::kRequest);
    const wire::Bytes b = Receive(&tag);
    if (tag != static_cast<int>(wire::Type::kWork)) {
      stopped = true;  // a Stop
      break;
    }
    wire::Work work;
    if (!wire::Decode(b.data(), b.size(), &work, &error)) break;
    if (work.items.empty()) {
      // No work was left for it: it ends as a worker does, and the test sees no fault.
      Send(wire::Encode(wire::Done{sent}), wire::Type::kDone);
      MPI_Finalize();
      return 0;
    }
    std::vector<storage::SampleRecord> records;
    worker.Run(work.items[0], &records);
    if (round >= honest) {
      if (mode == "duplicate") records.push_back(records.front());
      if (mode == "wrong_size") records.back().daf.pop_back();
      if (mode == "foreign") records.back().sample_index += 1000;
      if (mode == "bad_cell") records.back().cell_index = ready.cells;
      if (mode == "nan") {
        records.back().ok = true;
        records.back().error.clear();
        if (records.back().daf.empty()) records.back().daf.assign(ready.effects, 1.0);
        records.back().daf[0] = std::numeric_limits<double>::quiet_NaN();
      }
      if (mode == "garbage") {
        wire::Bytes junk = wire::EncodeRecords(records);
        for (std::size_t i = wire::kHeaderBytes; i < junk.size(); i += 7) junk[i] ^= 0x5A;
        Send(junk, wire::Type::kRecords);
        break;
      }
    }
    sent += static_cast<long>(records.size());
    Send(wire::EncodeRecords(records), wire::Type::kRecords);
    if (round >= honest) break;
  }
  // Rank 0 stops a faulty worker: answer its Stop with Done, as a worker does, and leave.
  while (!stopped) {
    Receive(&tag);
    stopped = tag == static_cast<int>(wire::Type::kStop);
  }
  Send(wire::Encode(wire::Done{sent}), wire::Type::kDone);
  MPI_Finalize();
  return 0;
}

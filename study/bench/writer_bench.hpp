// The study writer's benchmark (`bridgemc bench --writer`): how many samples a second the
// study's one writer (ResultWriter on a StudyStore) takes and commits, fed by a synthetic
// producer of ready records (no engine) into a new study file in a temporary directory, as fast
// as it can; the time runs from the first Submit to Finish (everything committed). With `wire`
// the records come as a study on MPI sends them (wire_format.hpp: messages of 64, encoded by a
// producer thread in a worker's place) and rank 0's work is timed with them: each message
// decoded, each record through the RecordGate, then submitted. Its own target
// (bridgemc::benchmarks): the program links it, the study service does not.
#pragma once

namespace bridgemc::study {

struct WriterBenchOptions {
  int effects = 15;       // per sample
  long samples = 100000;  // to commit (rounded up to whole cells of 20)
  int writer_batch = 64;  // samples per transaction
  bool wire = false;      // through the wire format and rank 0's gate
};

struct WriterBenchResult {
  long committed = 0;     // samples in the file at the end
  double seconds = 0;     // first Submit to Finish
  double file_bytes = 0;  // the study file's size
};

WriterBenchResult MeasureWriter(const WriterBenchOptions& options);

}  // namespace bridgemc::study

// Fuzz target: the wire format between the ranks of a study on MPI (wire_format.hpp). Any bytes
// go to every decoder and every decoded record through rank 0's gate; a decoder must refuse
// what it cannot read with a reason, never throw, crash or read past the end (ASan), and what
// it accepts must encode back to the same bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "record_gate.hpp"
#include "wire_format.hpp"

using namespace bridgemc::study;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  std::vector<bridgemc::storage::SampleRecord> records;
  if (wire::DecodeRecords(data, size, &records, &error)) {
    const wire::Bytes again = wire::EncodeRecords(records);
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
    RecordGate gate(4, 3, 1);
    for (const auto& r : records) {
      if (r.cell_index >= 0 && r.cell_index < 4) gate.Handed(1, {r.cell_index, {r.sample_index}});
      gate.Accept(1, r, &error);
    }
  } else if (error.empty()) {
    std::abort();  // a refusal always says why
  }
  wire::Setup s;
  wire::Ready r;
  wire::Request q;
  wire::Work w;
  wire::Done d;
  wire::Decode(data, size, &s, &error);
  wire::Decode(data, size, &r, &error);
  wire::Decode(data, size, &q, &error);
  if (wire::Decode(data, size, &w, &error)) {
    const wire::Bytes again = wire::Encode(w);
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  }
  wire::Decode(data, size, &d, &error);
  wire::DecodeEmpty(data, size, wire::Type::kStop, &error);
  return 0;
}

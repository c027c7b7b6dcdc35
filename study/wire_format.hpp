// The messages between the ranks of a study on MPI (cluster_runner.hpp), as bytes: what rank 0
// and a worker rank say to each other, encoded field by field, never a memory dump of a struct.
//
// Every message is a header, then its body:
//   u32 magic "BMCW" (0x57434D42; read back in another byte order it is refused), u16 wire
//   version (kVersion), u16 type, u32 body length, then the body.
// Integers are fixed-width two's complement, reals IEEE-754 binary64, in the order of the
// header's magic (every rank runs the same build on the same kind of CPU: Ready checks it);
// a string is u32 length + bytes, a vector u32 count + elements.
//
// Invariants: a decoder reads exactly the bytes it is given and refuses, as a value with its
// reason, never by throwing or by reading past the end: a short or long message, another magic
// or version, another type than asked for, a count beyond its limit (kMaxRecords records of at
// most limits::kMaxEffects effects, strings of kMaxText bytes). What a decoded record means
// (its cell, index and sizes against the study) is checked by rank 0's RecordGate.
//
// Version 1 (bridgemc 0.5.0). A change of any body's layout changes kVersion.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sample_record.hpp"
#include "sample_worker.hpp"

namespace bridgemc::study::wire {

inline constexpr std::uint32_t kMagic = 0x57434D42;  // "BMCW" in little-endian order
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 12;
inline constexpr std::uint32_t kMaxRecords = 65536;      // in one Records message
inline constexpr std::uint32_t kMaxText = 1 << 20;       // a string, but the configuration
inline constexpr std::uint32_t kMaxConfig = 256u << 20;  // the configuration JSON (a profile)
inline constexpr std::uint32_t kMaxWork = 4096;          // work items in one Work message

// The MPI tag of a message is its type.
enum class Type : std::uint16_t {
  kSetup = 1,    // 0 -> worker: the study to run
  kReady = 2,    // worker -> 0: built the plan (or why not), and what it is
  kRequest = 3,  // worker -> 0: wants this many more work items
  kWork = 4,     // 0 -> worker: work items; none = no more work
  kRecords = 5,  // worker -> 0: finished samples
  kDone = 6,     // worker -> 0: sent every record of its work; how many
  kStop = 7,     // 0 -> worker: stop now (interrupted or failed); send nothing more
  kQuit = 8,     // 0 -> worker, before Setup: there is no study to run (rank 0 refused it)
};
std::string TypeName(Type type);

using Bytes = std::vector<unsigned char>;

struct Setup {
  std::string program_version;  // rank 0's
  std::string config_json;      // the study's stored configuration
  std::int32_t batch = 1;       // samples of a cell in lockstep
};

struct Ready {
  std::string program_version, build;  // the worker's (BuildId)
  std::string error;                   // empty: the plan is built
  std::int32_t threads = 1;
  // The plan as the worker built it, for rank 0 to compare with its own.
  std::int32_t cells = 0, effects = 0, parameters = 0;
};

struct Request {
  std::int32_t items = 0;
};

struct Work {
  std::vector<WorkItem> items;
};

struct Done {
  std::int64_t records = 0;  // Records sent in all
};

// What identifies a build for bit identity: version, compiler, and the instruction-set
// extensions it was allowed (-march); ranks whose builds differ could round differently.
std::string BuildId();

Bytes Encode(const Setup& m);
Bytes Encode(const Ready& m);
Bytes Encode(const Request& m);
Bytes Encode(const Work& m);
Bytes Encode(const Done& m);
Bytes EncodeRecords(const std::vector<storage::SampleRecord>& records);
Bytes EncodeEmpty(Type type);  // kStop, kQuit

// The header's type of a message, after checking the magic, version and body length.
bool PeekType(const unsigned char* data, std::size_t size, Type* type, std::string* error);

bool Decode(const unsigned char* data, std::size_t size, Setup* m, std::string* error);
bool Decode(const unsigned char* data, std::size_t size, Ready* m, std::string* error);
bool Decode(const unsigned char* data, std::size_t size, Request* m, std::string* error);
bool Decode(const unsigned char* data, std::size_t size, Work* m, std::string* error);
bool Decode(const unsigned char* data, std::size_t size, Done* m, std::string* error);
bool DecodeRecords(const unsigned char* data, std::size_t size,
                   std::vector<storage::SampleRecord>* records, std::string* error);
bool DecodeEmpty(const unsigned char* data, std::size_t size, Type type, std::string* error);

}  // namespace bridgemc::study::wire

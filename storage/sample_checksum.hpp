// What ties a study file's samples to the configuration they were computed from (schema.hpp,
// invariant 10): the study's config_digest, XXH3-128 of its config_json, and each sample's
// checksum, XXH3-64 of the digest, the sample's place (cell and index) and every value the file
// holds of it (xxHash: Debian's libxxhash, a well-kept hash that costs the writer nothing it
// can measure: 2.5 KB a sample at 30 000 samples/s is 75 MB/s of its ~20 GB/s).
//
// A checksum is no signature: whoever recomputes it can forge it. It finds what an edit with
// sqlite3, a flipped bit or a file assembled from two studies leaves: a changed seed or damping
// in config_json (every sample's checksum then differs), a changed A_r or extreme (that
// sample's), a sample moved to another cell.
//
// The values are hashed as the file gives them back, one 64-bit word each (little-endian): a
// NaN (stored as NULL) as a word of its own, -0.0 as 0 (SQLite stores an integral REAL as an
// integer), every other double by its bits; integers as themselves; texts and lists after their
// length. So the writer's checksum of a record equals verify's of the row it reads back.
#pragma once

#include <cstdint>
#include <string>

#include "sample_record.hpp"

namespace bridgemc::storage {

// XXH3-128 of the configuration's text, as 32 lowercase hex digits.
std::string ConfigDigest(const std::string& config_json);

// XXH3-64 of `config_digest` and the record's place and every value the file stores of it (its
// error text, empty for a successful sample; its results, for a successful one), as a signed
// 64-bit integer for SQLite.
std::int64_t SampleChecksum(const std::string& config_digest, const SampleRecord& record);

}  // namespace bridgemc::storage

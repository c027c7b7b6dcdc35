// The wire format between the ranks of a study on MPI, and rank 0's check of what a worker sends
// (wire_format.hpp, record_gate.hpp): no MPI is needed for either.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>

#include "record_gate.hpp"
#include "wire_format.hpp"

using namespace bridgemc;
using namespace bridgemc::study;
using storage::SampleRecord;

namespace {

SampleRecord Record(int cell, int sample, int effects, int parameters, bool ok = true) {
  SampleRecord r;
  r.cell_index = cell;
  r.sample_index = sample;
  r.A_r = 1.25e-6 * (sample + 1);
  r.ok = ok;
  r.lift_off_steps = 3;
  r.max_contact_N = 123456.5;
  r.w_max_abs_deck = 0.0125;
  r.steps = 4000;
  r.wall_s = 0.0015;
  if (ok) {
    for (int e = 0; e < effects; ++e) {
      // Values whose last bits matter: a format that rounds would change them.
      r.daf.push_back(1.0 + std::nextafter(0.1 * e, 1.0));
      r.dyn_max.push_back(std::ldexp(1.0, -e) / 3.0);
      r.dyn_min.push_back(-std::ldexp(1.0, e) / 7.0);
      r.sta_max.push_back(1e-300 * (e + 1));
      r.sta_min.push_back(-0.0);
    }
  } else {
    r.error = "diverged at step 17 (t = 0.034 s)";
  }
  for (int p = 0; p < parameters; ++p) r.parameters.push_back(0.9 + 0.01 * p);
  return r;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool SameRecord(const SampleRecord& a, const SampleRecord& b) {
  return a.cell_index == b.cell_index && a.sample_index == b.sample_index &&
         std::memcmp(&a.A_r, &b.A_r, 8) == 0 && a.ok == b.ok && a.error == b.error &&
         a.lift_off_steps == b.lift_off_steps && a.max_contact_N == b.max_contact_N &&
         a.w_max_abs_deck == b.w_max_abs_deck && a.steps == b.steps && a.wall_s == b.wall_s &&
         SameBits(a.daf, b.daf) && SameBits(a.dyn_max, b.dyn_max) &&
         SameBits(a.dyn_min, b.dyn_min) && SameBits(a.sta_max, b.sta_max) &&
         SameBits(a.sta_min, b.sta_min) && SameBits(a.parameters, b.parameters);
}

}  // namespace

TEST_CASE("wire: every message comes back as it was sent, records bit for bit", "[unit]") {
  std::string error;
  std::vector<SampleRecord> sent = {Record(0, 0, 58, 0), Record(3, 17, 58, 0, false),
                                    Record(2, 4, 58, 0)};
  const wire::Bytes bytes = wire::EncodeRecords(sent);
  std::vector<SampleRecord> got;
  REQUIRE(wire::DecodeRecords(bytes.data(), bytes.size(), &got, &error));
  REQUIRE(got.size() == sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) CHECK(SameRecord(got[i], sent[i]));
  CHECK(std::signbit(got[0].sta_min[0]));  // -0.0 stays negative

  wire::Setup s{"0.5.0", R"({"name": "x"})", 16};
  const auto sb = wire::Encode(s);
  wire::Setup s2;
  REQUIRE(wire::Decode(sb.data(), sb.size(), &s2, &error));
  CHECK(s2.program_version == s.program_version);
  CHECK(s2.config_json == s.config_json);
  CHECK(s2.batch == 16);

  wire::Ready r{"0.5.0", wire::BuildId(), "", 4, 15, 58, 3};
  const auto rb = wire::Encode(r);
  wire::Ready r2;
  REQUIRE(wire::Decode(rb.data(), rb.size(), &r2, &error));
  CHECK((r2.build == r.build && r2.threads == 4 && r2.cells == 15 && r2.effects == 58 &&
         r2.parameters == 3 && r2.error.empty()));

  wire::Work w;
  w.items = {{2, {0, 1, 2, 5}}, {7, {16}}};
  const auto wb = wire::Encode(w);
  wire::Work w2;
  REQUIRE(wire::Decode(wb.data(), wb.size(), &w2, &error));
  REQUIRE(w2.items.size() == 2);
  CHECK((w2.items[0].cell == 2 && w2.items[0].samples == std::vector<int>{0, 1, 2, 5}));
  CHECK((w2.items[1].cell == 7 && w2.items[1].samples == std::vector<int>{16}));

  wire::Done d{123456789012};
  const auto db = wire::Encode(d);
  wire::Done d2;
  REQUIRE(wire::Decode(db.data(), db.size(), &d2, &error));
  CHECK(d2.records == d.records);
  const auto stop = wire::EncodeEmpty(wire::Type::kStop);
  CHECK(wire::DecodeEmpty(stop.data(), stop.size(), wire::Type::kStop, &error));
  CHECK(stop.size() == wire::kHeaderBytes);
}

TEST_CASE("wire: a cut, padded or altered message is refused with its reason", "[unit]") {
  const wire::Bytes bytes = wire::EncodeRecords({Record(1, 2, 5, 2), Record(1, 3, 5, 2, false)});
  std::vector<SampleRecord> got;
  std::string error;
  // Every prefix (the header says more than there is) and every prefix with its length
  // corrected (the fields run out): refused, never read past the end (ASan in the fuzz build).
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    error.clear();
    CHECK_FALSE(wire::DecodeRecords(bytes.data(), n, &got, &error));
    CHECK_FALSE(error.empty());
    if (n >= wire::kHeaderBytes) {
      wire::Bytes cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      const auto body = static_cast<std::uint32_t>(n - wire::kHeaderBytes);
      std::memcpy(cut.data() + 8, &body, 4);
      error.clear();
      CHECK_FALSE(wire::DecodeRecords(cut.data(), cut.size(), &got, &error));
      CHECK_FALSE(error.empty());
    }
  }
  // A byte too many.
  wire::Bytes longer = bytes;
  longer.push_back(0);
  const auto body = static_cast<std::uint32_t>(longer.size() - wire::kHeaderBytes);
  std::memcpy(longer.data() + 8, &body, 4);
  CHECK_FALSE(wire::DecodeRecords(longer.data(), longer.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("beyond the end"));
  // Magic (another byte order reads as another magic), version, type.
  wire::Bytes b = bytes;
  std::swap(b[0], b[3]);
  std::swap(b[1], b[2]);
  CHECK_FALSE(wire::DecodeRecords(b.data(), b.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("magic"));
  b = bytes;
  b[4] = 2;
  CHECK_FALSE(wire::DecodeRecords(b.data(), b.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("wire version 2"));
  b = bytes;
  b[6] = 99;
  CHECK_FALSE(wire::DecodeRecords(b.data(), b.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("unknown message type 99"));
  const auto done = wire::Encode(wire::Done{1});
  CHECK_FALSE(wire::DecodeRecords(done.data(), done.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("a Done message where a Records was expected"));
  // ok is a byte of 0 or 1; offset: header 12, count 4, cell 4, sample 4, A_r 8.
  b = bytes;
  b[wire::kHeaderBytes + 4 + 4 + 4 + 8] = 7;
  CHECK_FALSE(wire::DecodeRecords(b.data(), b.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("neither 0 nor 1"));
  // A count beyond its limit is refused before anything is allocated for it.
  b = bytes;
  const std::uint32_t huge = wire::kMaxRecords + 1;
  std::memcpy(b.data() + wire::kHeaderBytes, &huge, 4);
  CHECK_FALSE(wire::DecodeRecords(b.data(), b.size(), &got, &error));
  CHECK_THAT(error, Catch::Contains("beyond the limit"));
  // Work items: a batch of more than kMaxBatch samples, or of none.
  wire::Work w;
  w.items = {{0, std::vector<int>(kMaxBatch + 1, 0)}};
  auto wb = wire::Encode(w);
  wire::Work w2;
  CHECK_FALSE(wire::Decode(wb.data(), wb.size(), &w2, &error));
  CHECK_THAT(error, Catch::Contains("Work.items[].samples"));
  w.items = {{0, {}}};
  wb = wire::Encode(w);
  CHECK_FALSE(wire::Decode(wb.data(), wb.size(), &w2, &error));
  CHECK_THAT(error, Catch::Contains("empty"));
  // A setup's batch out of range.
  const auto sb = wire::Encode(wire::Setup{"0.5.0", "{}", kMaxBatch + 1});
  wire::Setup s;
  CHECK_FALSE(wire::Decode(sb.data(), sb.size(), &s, &error));
  CHECK_THAT(error, Catch::Contains("Setup.batch"));
}

TEST_CASE("rank 0's gate takes a sample once, from the rank it went to, with the study's sizes",
          "[unit]") {
  const int effects = 6, parameters = 2;
  RecordGate gate(4, effects, parameters);
  gate.Handed(1, {2, {0, 1, 2}});
  gate.Handed(2, {3, {0}});
  CHECK(gate.OutAt(1) == 3);
  CHECK(gate.OutAt(2) == 1);
  std::string why;
  CHECK(gate.Accept(1, Record(2, 0, effects, parameters), &why));
  CHECK(gate.Accept(1, Record(2, 1, effects, parameters, false), &why));
  CHECK(gate.OutAt(1) == 1);
  // Refusals change nothing: the same records are taken afterwards where they are right.
  auto refused = [&](int rank, const SampleRecord& r, const char* reason) {
    why.clear();
    const long out1 = gate.OutAt(1), out2 = gate.OutAt(2);
    const bool accepted = gate.Accept(rank, r, &why);
    CHECK_THAT(why, Catch::Contains(reason));
    CHECK(gate.OutAt(1) == out1);
    CHECK(gate.OutAt(2) == out2);
    return !accepted;
  };
  CHECK(refused(1, Record(2, 0, effects, parameters), "not out at any rank"));  // a duplicate
  CHECK(refused(1, Record(2, 9, effects, parameters), "not out at any rank"));  // never handed
  CHECK(refused(1, Record(3, 0, effects, parameters), "handed to rank 2"));
  CHECK(refused(1, Record(4, 0, effects, parameters), "no such cell"));
  CHECK(refused(1, Record(-1, 0, effects, parameters), "no such cell"));
  CHECK(refused(1, Record(2, 2, effects - 1, parameters), "where the study has 6 effects"));
  CHECK(refused(1, Record(2, 2, effects, parameters + 1), "drawn parameters"));
  SampleRecord nan = Record(2, 2, effects, parameters);
  nan.dyn_min[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK(refused(1, nan, "non-finite"));
  SampleRecord inf = Record(2, 2, effects, parameters);
  inf.daf[0] = std::numeric_limits<double>::infinity();
  CHECK(refused(1, inf, "non-finite"));
  SampleRecord failed_with_numbers = Record(2, 2, effects, parameters, false);
  failed_with_numbers.daf.assign(effects, 1.0);
  CHECK(refused(1, failed_with_numbers, "a failed sample has none"));
  SampleRecord no_reason = Record(2, 2, effects, parameters, false);
  no_reason.error.clear();
  CHECK(refused(1, no_reason, "without its reason"));
  SampleRecord ok_with_error = Record(2, 2, effects, parameters);
  ok_with_error.error.assign(3, 'x');  // (not = "x": GCC 12 -Wrestrict false positive)
  CHECK(refused(1, ok_with_error, "with an error message"));
  CHECK(gate.Accept(1, Record(2, 2, effects, parameters), &why));
  CHECK(gate.Accept(2, Record(3, 0, effects, parameters), &why));
  CHECK(gate.OutAt(1) == 0);
  CHECK(gate.OutAt(2) == 0);
}

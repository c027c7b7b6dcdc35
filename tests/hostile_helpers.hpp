// What the hostile-input tests share (test_hostile.cpp, test_hostile_files.cpp): cases and
// studies of the paper case with an edit, the check of an outcome, a file's bytes.
#pragma once

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "test_util.hpp"

namespace hostile {

using nlohmann::json;
using testutil::Exe;

inline const std::string& Paper() {
  static const std::string p = testutil::Source("examples/paper.json");
  return p;
}

// Writes the paper case with `edit` applied and returns the command line to simulate it.
inline std::string Case(const testutil::TempDir& dir, const std::function<void(json&)>& edit,
                        const std::string& name = "case.json") {
  json j = testutil::PaperJson();
  edit(j);
  testutil::WriteJson(dir.File(name), j);
  return Exe() + " simulate " + dir.File(name);
}

// A study of the paper case with `edit` applied; returns its file.
inline std::string Study(const testutil::TempDir& dir, const std::function<void(json&)>& edit,
                         const std::string& name = "study.json") {
  json j;
  j["name"] = "hostile";
  j["base"] = Paper();
  j["grid"] = {{"road_classes", {"C"}}, {"speeds_kmh", {100}}, {"load_cases", {3}}};
  j["samples_per_cell"] = 4;
  j["writer"] = {{"batch_samples", 4}, {"batch_seconds", 0.05}};
  edit(j);
  testutil::WriteJson(dir.File(name), j);
  return dir.File(name);
}

// A complete study of two cells (classes B and C) of 4 samples in `dir`: its file.
inline std::string CompleteStudy(const testutil::TempDir& dir,
                                 const std::string& name = "s.sqlite") {
  const std::string db = dir.File(name);
  REQUIRE(testutil::Run(Exe() + " study run " +
                        Study(dir,
                              [](json& j) {
                                j["grid"]["road_classes"] = {"B", "C"};
                              }) +
                        " --db " + db)
              .exit_code == 0);
  return db;
}

inline void Expect(const testutil::CommandResult& r, int code, const std::string& message) {
  INFO(r.out);
  CHECK(r.exit_code == code);
  CHECK_THAT(r.out, Catch::Contains(message));
}

inline bool Exists(const std::string& path) { return std::filesystem::exists(path); }

// A file's bytes (empty if there is none).
inline std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Flips the lowest bit of the first place in `file` that holds `value` as SQLite stores a REAL
// (8 bytes, big-endian): a bit flipped on disk in that value. False if no place holds it.
inline bool FlipStoredBit(const std::string& file, double value) {
  std::string bytes = Bytes(file);
  std::uint64_t bits;
  std::memcpy(&bits, &value, 8);
  std::string big(8, '\0');
  for (int i = 0; i < 8; ++i) big[i] = static_cast<char>((bits >> (56 - 8 * i)) & 0xff);
  const auto at = bytes.find(big);
  if (at == std::string::npos) return false;
  bytes[at + 7] = static_cast<char>(bytes[at + 7] ^ 1);
  std::ofstream(file, std::ios::binary) << bytes;
  return true;
}

}  // namespace hostile

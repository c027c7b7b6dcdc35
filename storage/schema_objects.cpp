#include "schema_objects.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "daf_statistics_fields.hpp"
#include "schema.hpp"

namespace bridgemc::storage {

namespace {

struct Object {
  std::string type, name, table, sql;
  bool has_sql = false;
};

std::vector<Object> Objects(Database& db, const std::string& schema) {
  std::vector<Object> out;
  Statement s = db.Prepare("SELECT type, name, tbl_name, sql FROM " + schema +
                           ".sqlite_master ORDER BY type, name");
  while (s.Step()) out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Text(3), !s.IsNull(3)});
  return out;
}

// A table's columns as a set: (name, declared type, hidden).
using Columns = std::set<std::tuple<std::string, std::string, std::int64_t>>;
Columns ColumnsOf(Database& db, const std::string& schema, const std::string& table) {
  Columns c;
  Statement s = db.Prepare("SELECT name, type, hidden FROM pragma_table_xinfo(?, ?)");
  s.Bind(1, table).Bind(2, schema);
  while (s.Step()) c.insert({s.Text(0), s.Text(1), s.Int(2)});
  return c;
}

// SQLite's own tables, which ANALYZE (or AUTOINCREMENT) makes: not bridgemc's, harmless.
bool SqliteOwn(const Object& o) {
  return o.type == "table" && (o.name == "sqlite_sequence" || o.name.rfind("sqlite_stat", 0) == 0);
}

// The tables, views and explicit indexes of an older version, by name (from the files of
// bridgemc 0.1 to 0.5: tests/data/study_v1.db to study_v4.db). Their automatic indexes (of
// UNIQUE and PRIMARY KEY constraints) are allowed on any of their tables.
struct OldSchema {
  std::vector<std::string> tables, views, indexes;
};
const OldSchema& OldObjects(int version) {
  static const OldSchema v1{
      {"studies", "cells", "samples", "commits", "points", "sample_points", "cell_point_stats"},
      {"daf_stats", "daf_envelope", "cell_summary"},
      {"samples_by_cell", "commits_by_study"}};
  static const OldSchema v2{
      {"studies", "cells", "effects", "samples", "sample_effects", "cell_effect_stats", "commits"},
      {"daf_stats", "daf_envelope", "points", "sample_points", "cell_point_stats", "cell_summary"},
      {"samples_by_cell", "commits_by_study"}};
  static const OldSchema v3 = [] {
    OldSchema s = v2;
    s.tables.push_back("parameters");
    s.tables.push_back("sample_parameters");
    s.views.push_back("sample_parameter_values");
    return s;
  }();
  return version == 1 ? v1 : version == 2 ? v2 : v3;  // version 4 has version 3's objects
}

std::string Describe(const Object& o) {
  return "it holds a" + std::string(o.type == "index" ? "n " : " ") + o.type + " \"" + o.name +
         "\"";
}

// "a, b and c" of at most three names (and how many more).
std::string Names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i)
    s += (i == 0                                            ? ""
          : i + 1 == std::min<std::size_t>(names.size(), 3) ? " and "
                                                            : ", ") +
         names[i];
  if (names.size() > 3) s += " (" + std::to_string(names.size() - 3) + " more)";
  return s;
}

void CheckOld(const std::vector<Object>& found, int version, std::vector<std::string>* problems) {
  const OldSchema& want = OldObjects(version);
  auto listed = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  std::set<std::string> seen;
  for (const Object& o : found) {
    if (SqliteOwn(o)) continue;
    seen.insert(o.type + " " + o.name);
    const bool known =
        (o.type == "table" && listed(want.tables, o.name)) ||
        (o.type == "view" && listed(want.views, o.name)) ||
        (o.type == "index" &&
         (o.has_sql ? listed(want.indexes, o.name)
                    : o.name.rfind("sqlite_autoindex_", 0) == 0 && listed(want.tables, o.table)));
    if (!known)
      problems->push_back(
          Describe(o) + (o.type == "trigger" ? " on " + o.table : "") +
          " that no bridgemc of schema version " + std::to_string(version) + " made" +
          (o.type == "trigger" ? " (it would run its SQL when the file is written)" : ""));
  }
  for (const auto* group : {&want.tables, &want.views, &want.indexes}) {
    const char* type = group == &want.tables ? "table" : group == &want.views ? "view" : "index";
    for (const std::string& name : *group)
      if (!seen.count(std::string(type) + " " + name))
        problems->push_back("it lacks the " + std::string(type) + " \"" + name +
                            "\" of schema version " + std::to_string(version));
  }
}

}  // namespace

std::vector<std::string> TableNames(Database& db) {
  std::vector<std::string> names;
  Statement s = db.Prepare("SELECT name FROM main.sqlite_master WHERE type = 'table'");
  while (s.Step()) names.push_back(s.Text(0));
  return names;
}

std::vector<std::string> CheckSchemaObjects(Database& db, int version) {
  std::vector<std::string> problems;
  const std::vector<Object> found = Objects(db, "main");
  if (version < kPackedResultsVersion) {
    CheckOld(found, version, &problems);
    return problems;
  }
  // Version 5 and 6: against the schema made in memory for the file's effects.
  std::int64_t effects = 0;
  try {
    effects = db.QueryInt("SELECT COUNT(*) FROM main.effects").value_or(0);
  } catch (const SqliteError&) {
    problems.push_back("it has no table \"effects\"");
    return problems;
  }
  Database reference(":memory:", Database::Mode::kReadWriteCreate);
  reference.Exec(
      SchemaSql(static_cast<int>(std::clamp<std::int64_t>(effects, 0, 1000000)), version));
  std::map<std::string, Object> want;
  for (const Object& o : Objects(reference, "main")) want[o.name] = o;
  // The columns added after the file's version: version 6's digest and checksums, and the
  // statistics (daf_statistics_fields.hpp).
  std::set<std::pair<std::string, std::string>> added_later;
  if (version < kChecksumVersion)
    added_later = {{"studies", "config_digest"}, {"samples", "checksum"}};
  for (const DafStatisticField& f : kDafStatisticFields)
    if (f.since_version > version) added_later.insert({"cell_effect_stats", f.name});
  std::set<std::string> seen;
  for (const Object& o : found) {
    if (SqliteOwn(o)) continue;
    const auto w = want.find(o.name);
    if (o.type == "trigger") {
      problems.push_back(Describe(o) + " on " + o.table +
                         " that bridgemc did not make (it would run its SQL when the file is "
                         "written)");
      continue;
    }
    if (w == want.end() || w->second.type != o.type) {
      problems.push_back(Describe(o) + " that bridgemc did not make");
      continue;
    }
    seen.insert(o.name);
    if ((o.type == "view" || o.type == "index") &&
        (o.has_sql != w->second.has_sql || o.sql != w->second.sql || o.table != w->second.table)) {
      problems.push_back("the " + o.type + " \"" + o.name +
                         "\" is not bridgemc's: its SQL was changed");
      continue;
    }
    if (o.type == "table") {
      Columns expected = ColumnsOf(reference, "main", o.name);
      for (auto it = expected.begin(); it != expected.end();)
        it = added_later.count({o.name, std::get<0>(*it)}) ? expected.erase(it) : std::next(it);
      const Columns have = ColumnsOf(db, "main", o.name);
      if (have != expected) {
        std::vector<std::string> missing, extra;
        for (const auto& c : expected)
          if (!have.count(c)) missing.push_back(std::get<0>(c));
        for (const auto& c : have)
          if (!expected.count(c)) extra.push_back(std::get<0>(c));
        std::string what = "the table \"" + o.name + "\"";
        if (!missing.empty())
          what +=
              " lacks the column" + std::string(missing.size() > 1 ? "s " : " ") + Names(missing);
        if (!missing.empty() && !extra.empty()) what += " and";
        if (!extra.empty())
          what += " has the column" + std::string(extra.size() > 1 ? "s " : " ") + Names(extra) +
                  ", not schema version " + std::to_string(version) + "'s (or of another type)";
        problems.push_back(what);
      }
    }
  }
  for (const auto& [name, o] : want)
    if (!seen.count(name)) problems.push_back("it lacks the " + o.type + " \"" + name + "\"");
  return problems;
}

}  // namespace bridgemc::storage

// One table per enum that JSON, the command line and printing share: {value, name} pairs, and
// the lookups every such table needs. An enum's table lives beside its Name/FromName functions
// (FromName parses through ParseIn, whose message lists the table's names); a name is never
// compared as a free string elsewhere, and no message types the names again.
#pragma once

#include <cstddef>
#include <string>

#include "bridgemc/config_error.hpp"

namespace bridgemc {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table` ("?" if it has none: a table missing an enumerator).
template <class E, std::size_t N>
std::string NameIn(const EnumName<E> (&table)[N], E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// The value named `name` in `table` into *value; false if no entry has that name.
template <class E, std::size_t N>
bool ValueIn(const EnumName<E> (&table)[N], const std::string& name, E* value) {
  for (const auto& e : table) {
    if (name == e.name) {
      *value = e.value;
      return true;
    }
  }
  return false;
}

// "a, b, c": the names of a table, for messages.
template <class E, std::size_t N>
std::string NamesIn(const EnumName<E> (&table)[N]) {
  std::string names;
  for (const auto& e : table) names.append(names.empty() ? "" : ", ").append(e.name);
  return names;
}

// "\"a\", \"b\" or \"c\"": the names of a table quoted, for "must be ..." messages; `more`
// (for instance "a distribution") is the last alternative when the value may be something else.
template <class E, std::size_t N>
std::string QuotedNamesIn(const EnumName<E> (&table)[N], const char* more = nullptr) {
  std::string names;
  const std::size_t n = N + (more ? 1 : 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) names += i + 1 == n ? " or " : ", ";
    if (i == N) {
      names += more;
      continue;
    }
    names += '"';  // (piece by piece: GCC 12 warns falsely of -Wrestrict on "\"" + std::string)
    names += table[i].name;
    names += '"';
  }
  return names;
}

// The value named `name` in `table`; a name not in it throws ConfigError(field, "must be " +
// QuotedNamesIn(table)): the one parse of every enum, JSON and command line alike.
template <class E, std::size_t N>
E ParseIn(const EnumName<E> (&table)[N], const std::string& name, const std::string& field) {
  E value{};
  if (!ValueIn(table, name, &value)) throw ConfigError(field, "must be " + QuotedNamesIn(table));
  return value;
}

}  // namespace bridgemc

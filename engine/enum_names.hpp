// One table per enum that JSON, the command line and printing share: {value, name} pairs, and
// the two lookups every such table needs. An enum's table lives beside its Name/FromName
// functions; a name is never compared as a free string elsewhere.
#pragma once

#include <cstddef>
#include <string>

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

}  // namespace bridgemc

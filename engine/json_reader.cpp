#include "json_reader.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace bridgemc {

std::string IndexPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

double AsNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) throw ConfigError(path, "must be a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw ConfigError(path, "must be finite");
  return v;
}

int AsInteger(const Json& value, const std::string& path) {
  if (!value.is_number_integer()) {
    if (value.is_number_float()) {
      const double v = value.get<double>();
      if (std::floor(v) == v && std::abs(v) < 2e9) return static_cast<int>(v);
    }
    throw ConfigError(path, "must be an integer");
  }
  const auto v = value.get<long long>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw ConfigError(path, "is out of range");
  return static_cast<int>(v);
}

std::string AsString(const Json& value, const std::string& path) {
  if (!value.is_string()) throw ConfigError(path, "must be a string");
  return value.get<std::string>();
}

ObjectReader::ObjectReader(const Json& json, std::string path)
    : json_(json), path_(std::move(path)) {
  if (!json_.is_object())
    throw ConfigError(path_.empty() ? "configuration" : path_, "must be an object");
}

bool ObjectReader::Has(std::string_view key) const { return json_.contains(key); }

std::string ObjectReader::Path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const Json& ObjectReader::Get(std::string_view key) {
  auto it = json_.find(key);
  if (it == json_.end()) throw ConfigError(Path(key), "missing field");
  used_.insert(std::string(key));
  return *it;
}

double ObjectReader::Number(std::string_view key) { return AsNumber(Get(key), Path(key)); }
int ObjectReader::Integer(std::string_view key) { return AsInteger(Get(key), Path(key)); }
std::string ObjectReader::String(std::string_view key) { return AsString(Get(key), Path(key)); }

std::vector<double> ObjectReader::Numbers(std::string_view key) {
  const Json& a = Get(key);
  if (!a.is_array()) throw ConfigError(Path(key), "must be an array of numbers");
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(AsNumber(a[i], IndexPath(Path(key), i)));
  return out;
}

void ObjectReader::Optional(std::string_view key, double* value) {
  if (Has(key)) *value = Number(key);
}
void ObjectReader::Optional(std::string_view key, int* value) {
  if (Has(key)) *value = Integer(key);
}
void ObjectReader::Optional(std::string_view key, std::uint64_t* value) {
  if (!Has(key)) return;
  const Json& v = Get(key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
    throw ConfigError(Path(key), "must be a non-negative integer");
  *value = v.get<std::uint64_t>();
}
void ObjectReader::Optional(std::string_view key, bool* value) {
  if (!Has(key)) return;
  const Json& v = Get(key);
  if (!v.is_boolean()) throw ConfigError(Path(key), "must be true or false");
  *value = v.get<bool>();
}
void ObjectReader::Optional(std::string_view key, std::string* value) {
  if (Has(key)) *value = String(key);
}
void ObjectReader::Optional(std::string_view key, std::vector<double>* value) {
  if (Has(key)) *value = Numbers(key);
}

ObjectReader ObjectReader::Object(std::string_view key) {
  return ObjectReader(Get(key), Path(key));
}

const Json& ObjectReader::Array(std::string_view key) {
  const Json& a = Get(key);
  if (!a.is_array()) throw ConfigError(Path(key), "must be an array");
  return a;
}

const Json& ObjectReader::Raw(std::string_view key) { return Get(key); }

void ObjectReader::Finish() const {
  for (auto it = json_.begin(); it != json_.end(); ++it) {
    if (!used_.count(it.key())) throw ConfigError(Path(it.key()), "unknown key");
  }
}

Json ReadJsonFile(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw ConfigError(filename, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return Json::parse(buffer.str());
  } catch (const Json::parse_error& e) {
    throw ConfigError(filename, std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace bridgemc

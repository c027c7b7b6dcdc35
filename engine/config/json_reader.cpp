#include "bridgemc/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "bridgemc/input_file.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"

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
  constexpr double kMax = std::numeric_limits<int>::max(), kMin = std::numeric_limits<int>::min();
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (std::floor(v) == v) {
      if (v < kMin || v > kMax)
        throw ConfigError(path, "is out of range (an integer from " + Num(kMin) + " to " +
                                    Num(kMax) + "), got " + Num(v));
      return static_cast<int>(v);
    }
    throw ConfigError(path, "must be an integer");
  }
  if (value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(kMax))
    throw ConfigError(path, "is out of range (at most " + Num(kMax) + ")");
  if (!value.is_number_integer()) throw ConfigError(path, "must be an integer");
  const auto v = value.get<long long>();
  if (v < kMin || v > kMax)
    throw ConfigError(path, "is out of range (an integer from " + Num(kMin) + " to " + Num(kMax) +
                                "), got " + std::to_string(v));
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

namespace {

// A SAX handler that builds the DOM (nlohmann's own builder) and keeps the path of the value being
// read, so that every parse-time refusal names its field.
class CheckedSax {
 public:
  CheckedSax(Json* root, std::string source) : dom_(*root, true), source_(std::move(source)) {}

  bool null() { return Value() && dom_.null(); }
  bool boolean(bool v) { return Value() && dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return Value() && dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return Value() && dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    return Value() && dom_.number_float(v, s);
  }
  bool string(Json::string_t& v) { return Value() && dom_.string(v); }
  bool binary(Json::binary_t& v) { return Value() && dom_.binary(v); }
  bool start_object(std::size_t n) {
    Value();
    Push(true);
    return dom_.start_object(n);
  }
  bool key(Json::string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second)
      throw ConfigError(Join(k), "the key is given twice in one object");
    f.key = k;
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    Value();
    Push(false);
    return dom_.start_array(n);
  }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    if (e.id == 406)  // out_of_range: number overflow
      throw ConfigError(Prefixed(NextPath()), "the number " + token +
                                                  " does not fit a double (overflow); give a "
                                                  "finite value");
    std::string what = e.what();
    // Drop the library's "[json.exception.parse_error.101] parse error at line 1, column 2: "
    // prefix, keep its reason.
    if (const auto colon = what.rfind(": "); colon != std::string::npos)
      what = what.substr(colon + 2);
    const std::string where = NextPath();
    throw ConfigError(source_, "invalid JSON at byte " + std::to_string(position) +
                                   (where.empty() ? "" : " (in " + where + ")") + ": " + what);
  }

 private:
  struct Frame {
    bool object;
    std::string key;  // object: the current key
    long index = -1;  // array: the current element
    std::set<std::string, std::less<>> keys;
  };
  // A value starts: in an array it is the next element.
  bool Value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  void Push(bool object) {
    if (static_cast<int>(frames_.size()) >= limits::kMaxJsonDepth)
      throw ConfigError(Prefixed(CurrentPath()), "nested deeper than " +
                                                     std::to_string(limits::kMaxJsonDepth) +
                                                     " levels; a configuration needs 5");
    frames_.push_back(Frame{object, {}, -1, {}});
  }
  // Path of the value being read (after Value()): the containers' keys and indexes.
  std::string CurrentPath() const { return PathOf(frames_.size(), 0); }
  // Path of the value about to be read (a value whose token failed: Value() was not called).
  std::string NextPath() const {
    return PathOf(frames_.size(), !frames_.empty() && !frames_.back().object ? 1 : 0);
  }
  // The path through the first `depth` frames; `next` adds to the last array's index.
  std::string PathOf(std::size_t depth, long next) const {
    std::string p;
    for (std::size_t i = 0; i < depth; ++i) {
      const Frame& f = frames_[i];
      if (f.object) {
        if (!f.keys.empty()) p = p.empty() ? f.key : p + "." + f.key;
      } else {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "[" + std::string&&.
        p += '[';
        p += std::to_string(std::max(0L, f.index + (i + 1 == depth ? next : 0)));
        p += ']';
      }
      if (p.size() > 120) return p.substr(0, 120) + "...";
    }
    return p;
  }
  // Path of `key` in the object being read.
  std::string Join(const std::string& key) const {
    std::string p = PathOf(frames_.size() - 1, 0);
    return Prefixed(p.empty() ? key : p + "." + key);
  }
  std::string Prefixed(const std::string& path) const { return path.empty() ? source_ : path; }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::string source_;
  std::vector<Frame> frames_;
};

}  // namespace

Json ParseJsonText(const std::string& text, const std::string& source) {
  if (text.size() > limits::kMaxJsonBytes)
    throw ConfigError(source, "is larger than " + std::to_string(limits::kMaxJsonBytes >> 20) +
                                  " MiB; a configuration is a few kB");
  Json root;
  CheckedSax sax(&root, source);
  Json::sax_parse(text, &sax);
  return root;
}

Json ReadJsonFile(const std::string& filename) {
  // A regular file of at most the limit (input_file.hpp): /dev/zero, a FIFO or a log file never
  // fills the memory or waits.
  return ParseJsonText(ReadInputFile(filename, "", limits::kMaxJsonBytes), filename);
}

}  // namespace bridgemc

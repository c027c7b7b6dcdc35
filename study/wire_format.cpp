#include "wire_format.hpp"

#include <cstring>

#include "bridgemc/enum_names.hpp"
#include "bridgemc/limits.hpp"

namespace bridgemc::study::wire {

namespace {

inline constexpr std::uint32_t kMaxParameters = 65536;  // drawn values of one sample

class Out {
 public:
  explicit Out(Type type) {
    U32(kMagic);
    U16(kVersion);
    U16(static_cast<std::uint16_t>(type));
    U32(0);  // body length, set by Finish
  }
  void U8(std::uint8_t v) { Raw(&v, 1); }
  void U16(std::uint16_t v) { Raw(&v, 2); }
  void U32(std::uint32_t v) { Raw(&v, 4); }
  void I32(std::int32_t v) { Raw(&v, 4); }
  void I64(std::int64_t v) { Raw(&v, 8); }
  void F64(double v) { Raw(&v, 8); }
  void Str(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    Raw(s.data(), s.size());
  }
  void Reals(const std::vector<double>& v) {
    U32(static_cast<std::uint32_t>(v.size()));
    Raw(v.data(), v.size() * sizeof(double));
  }
  Bytes Finish() {
    const auto body = static_cast<std::uint32_t>(bytes_.size() - kHeaderBytes);
    std::memcpy(bytes_.data() + 8, &body, 4);
    return std::move(bytes_);
  }

 private:
  void Raw(const void* p, std::size_t n) {
    if (n == 0) return;  // p may be null (an empty vector's data)
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    std::memcpy(bytes_.data() + at, p, n);
  }
  Bytes bytes_;
};

// Reads a message's body; the first failure sticks and says what was being read.
class In {
 public:
  In(const unsigned char* data, std::size_t size, Type type, std::string* error)
      : p_(data), end_(data + size), error_(error) {
    Type got;
    if (!PeekType(data, size, &got, error)) {
      ok_ = false;
      return;
    }
    if (got != type) {
      Fail(std::string("a ") + TypeName(got) + " message where a " + TypeName(type) +
           " was expected");
      return;
    }
    p_ += kHeaderBytes;
  }
  bool U8(std::uint8_t* v, const char* what) { return Raw(v, 1, what); }
  bool I32(std::int32_t* v, const char* what) { return Raw(v, 4, what); }
  bool U32(std::uint32_t* v, const char* what) { return Raw(v, 4, what); }
  bool I64(std::int64_t* v, const char* what) { return Raw(v, 8, what); }
  bool F64(double* v, const char* what) { return Raw(v, 8, what); }
  bool Count(std::uint32_t* n, std::uint32_t max, const char* what) {
    if (!U32(n, what)) return false;
    if (*n > max)
      return Fail(std::string(what) + ": count " + std::to_string(*n) + " beyond the limit " +
                  std::to_string(max));
    return true;
  }
  bool Str(std::string* s, std::uint32_t max, const char* what) {
    std::uint32_t n;
    if (!Count(&n, max, what)) return false;
    if (!Has(n, what)) return false;
    s->assign(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return true;
  }
  bool Reals(std::vector<double>* v, std::uint32_t max, const char* what) {
    std::uint32_t n;
    if (!Count(&n, max, what)) return false;
    if (!Has(std::size_t{n} * sizeof(double), what)) return false;
    v->resize(n);
    if (n > 0) std::memcpy(v->data(), p_, std::size_t{n} * sizeof(double));  // data() may be null
    p_ += std::size_t{n} * sizeof(double);
    return true;
  }
  // The whole body read, nothing left over.
  bool End() {
    if (!ok_) return false;
    if (p_ != end_)
      return Fail(std::to_string(end_ - p_) + " bytes beyond the end of the message's fields");
    return true;
  }
  bool ok() const { return ok_; }
  bool Fail(const std::string& why) {
    if (ok_ && error_) *error_ = why;
    ok_ = false;
    return false;
  }

 private:
  bool Has(std::size_t n, const char* what) {
    if (!ok_) return false;
    if (static_cast<std::size_t>(end_ - p_) < n)
      return Fail(std::string("the message ends inside ") + what);
    return true;
  }
  bool Raw(void* v, std::size_t n, const char* what) {
    if (!Has(n, what)) return false;
    std::memcpy(v, p_, n);
    p_ += n;
    return true;
  }
  const unsigned char* p_;
  const unsigned char* end_;
  std::string* error_;
  bool ok_ = true;
};

}  // namespace

// The message types' names, for messages (enum_names.hpp).
constexpr EnumName<Type> kTypeNames[] = {{Type::kSetup, "Setup"},     {Type::kReady, "Ready"},
                                         {Type::kRequest, "Request"}, {Type::kWork, "Work"},
                                         {Type::kRecords, "Records"}, {Type::kDone, "Done"},
                                         {Type::kStop, "Stop"},       {Type::kQuit, "Quit"}};

std::string TypeName(Type type) { return NameIn(kTypeNames, type); }

std::string BuildId() {
  std::string id = std::string("bridgemc ") + BRIDGEMC_VERSION + ", " + __VERSION__;
  // The extensions that change which instructions the compiler may choose (-march).
#ifdef __AVX512F__
  id += " avx512f";
#endif
#ifdef __AVX2__
  id += " avx2";
#endif
#ifdef __AVX__
  id += " avx";
#endif
#ifdef __FMA__
  id += " fma";
#endif
#ifdef __SSE4_2__
  id += " sse4.2";
#endif
#ifdef __aarch64__
  id += " aarch64";
#endif
  return id;
}

bool PeekType(const unsigned char* data, std::size_t size, Type* type, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (size < kHeaderBytes)
    return fail("a message of " + std::to_string(size) + " bytes, shorter than its header");
  std::uint32_t magic, body;
  std::uint16_t version, t;
  std::memcpy(&magic, data, 4);
  std::memcpy(&version, data + 4, 2);
  std::memcpy(&t, data + 6, 2);
  std::memcpy(&body, data + 8, 4);
  if (magic != kMagic) return fail("not a bridgemc message (its magic is wrong)");
  if (version != kVersion)
    return fail("wire version " + std::to_string(version) + ", this bridgemc speaks " +
                std::to_string(kVersion));
  if (t < static_cast<std::uint16_t>(Type::kSetup) || t > static_cast<std::uint16_t>(Type::kQuit))
    return fail("unknown message type " + std::to_string(t));
  if (body != size - kHeaderBytes)
    return fail("a message whose header says " + std::to_string(body) + " bytes and holds " +
                std::to_string(size - kHeaderBytes));
  *type = static_cast<Type>(t);
  return true;
}

Bytes Encode(const Setup& m) {
  Out o(Type::kSetup);
  o.Str(m.program_version);
  o.Str(m.config_json);
  o.I32(m.batch);
  return o.Finish();
}

bool Decode(const unsigned char* data, std::size_t size, Setup* m, std::string* error) {
  In in(data, size, Type::kSetup, error);
  in.Str(&m->program_version, kMaxText, "Setup.program_version");
  in.Str(&m->config_json, kMaxConfig, "Setup.config_json");
  in.I32(&m->batch, "Setup.batch");
  if (!in.End()) return false;
  if (m->batch < 1 || m->batch > kMaxBatch) return in.Fail("Setup.batch: out of range");
  return true;
}

Bytes Encode(const Ready& m) {
  Out o(Type::kReady);
  o.Str(m.program_version);
  o.Str(m.build);
  o.Str(m.error);
  o.I32(m.threads);
  o.I32(m.cells);
  o.I32(m.effects);
  o.I32(m.parameters);
  return o.Finish();
}

bool Decode(const unsigned char* data, std::size_t size, Ready* m, std::string* error) {
  In in(data, size, Type::kReady, error);
  in.Str(&m->program_version, kMaxText, "Ready.program_version");
  in.Str(&m->build, kMaxText, "Ready.build");
  in.Str(&m->error, kMaxText, "Ready.error");
  in.I32(&m->threads, "Ready.threads");
  in.I32(&m->cells, "Ready.cells");
  in.I32(&m->effects, "Ready.effects");
  in.I32(&m->parameters, "Ready.parameters");
  return in.End();
}

Bytes Encode(const Request& m) {
  Out o(Type::kRequest);
  o.I32(m.items);
  return o.Finish();
}

bool Decode(const unsigned char* data, std::size_t size, Request* m, std::string* error) {
  In in(data, size, Type::kRequest, error);
  in.I32(&m->items, "Request.items");
  if (!in.End()) return false;
  if (m->items < 1 || m->items > static_cast<std::int32_t>(kMaxWork))
    return in.Fail("Request.items: out of range");
  return true;
}

Bytes Encode(const Work& m) {
  Out o(Type::kWork);
  o.U32(static_cast<std::uint32_t>(m.items.size()));
  for (const WorkItem& w : m.items) {
    o.I32(w.cell);
    o.U32(static_cast<std::uint32_t>(w.samples.size()));
    for (int s : w.samples) o.I32(s);
  }
  return o.Finish();
}

bool Decode(const unsigned char* data, std::size_t size, Work* m, std::string* error) {
  In in(data, size, Type::kWork, error);
  std::uint32_t n = 0;
  in.Count(&n, kMaxWork, "Work.items");
  m->items.clear();
  for (std::uint32_t i = 0; i < n && in.ok(); ++i) {
    WorkItem w;
    std::uint32_t k = 0;
    in.I32(&w.cell, "Work.items[].cell");
    if (!in.Count(&k, kMaxBatch, "Work.items[].samples")) break;  // k is not a size then
    if (k == 0) return in.Fail("Work.items[].samples: empty");
    w.samples.resize(k);
    for (std::uint32_t j = 0; j < k; ++j) in.I32(&w.samples[j], "Work.items[].samples[]");
    m->items.push_back(std::move(w));
  }
  return in.End();
}

Bytes Encode(const Done& m) {
  Out o(Type::kDone);
  o.I64(m.records);
  return o.Finish();
}

bool Decode(const unsigned char* data, std::size_t size, Done* m, std::string* error) {
  In in(data, size, Type::kDone, error);
  in.I64(&m->records, "Done.records");
  return in.End();
}

Bytes EncodeRecords(const std::vector<storage::SampleRecord>& records) {
  Out o(Type::kRecords);
  o.U32(static_cast<std::uint32_t>(records.size()));
  for (const storage::SampleRecord& r : records) {
    o.I32(r.cell_index);
    o.I32(r.sample_index);
    o.F64(r.A_r);
    o.U8(r.ok ? 1 : 0);
    o.Str(r.error);
    o.I64(r.lift_off_steps);
    o.F64(r.max_contact_N);
    o.F64(r.w_max_abs_deck);
    o.I64(r.steps);
    o.F64(r.wall_s);
    for (const auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min}) o.Reals(*v);
    o.Reals(r.parameters);
  }
  return o.Finish();
}

bool DecodeRecords(const unsigned char* data, std::size_t size,
                   std::vector<storage::SampleRecord>* records, std::string* error) {
  In in(data, size, Type::kRecords, error);
  std::uint32_t n = 0;
  in.Count(&n, kMaxRecords, "Records.count");
  records->clear();
  for (std::uint32_t i = 0; i < n && in.ok(); ++i) {
    storage::SampleRecord r;
    std::uint8_t ok = 0;
    std::int64_t lift_off = 0, steps = 0;
    in.I32(&r.cell_index, "Records[].cell");
    in.I32(&r.sample_index, "Records[].sample");
    in.F64(&r.A_r, "Records[].A_r");
    in.U8(&ok, "Records[].ok");
    if (in.ok() && ok > 1) return in.Fail("Records[].ok: neither 0 nor 1");
    r.ok = ok == 1;
    in.Str(&r.error, kMaxText, "Records[].error");
    in.I64(&lift_off, "Records[].lift_off_steps");
    in.F64(&r.max_contact_N, "Records[].max_contact_N");
    in.F64(&r.w_max_abs_deck, "Records[].w_max_abs_deck");
    in.I64(&steps, "Records[].steps");
    in.F64(&r.wall_s, "Records[].wall_s");
    r.lift_off_steps = static_cast<long>(lift_off);
    r.steps = static_cast<long>(steps);
    const auto max_effects = static_cast<std::uint32_t>(limits::kMaxEffects);
    in.Reals(&r.daf, max_effects, "Records[].daf");
    in.Reals(&r.dyn_max, max_effects, "Records[].dyn_max");
    in.Reals(&r.dyn_min, max_effects, "Records[].dyn_min");
    in.Reals(&r.sta_max, max_effects, "Records[].sta_max");
    in.Reals(&r.sta_min, max_effects, "Records[].sta_min");
    in.Reals(&r.parameters, kMaxParameters, "Records[].parameters");
    if (in.ok()) records->push_back(std::move(r));
  }
  return in.End();
}

Bytes EncodeEmpty(Type type) { return Out(type).Finish(); }

bool DecodeEmpty(const unsigned char* data, std::size_t size, Type type, std::string* error) {
  In in(data, size, type, error);
  return in.End();
}

}  // namespace bridgemc::study::wire

#include "roamer/bag/msg_codec.h"

#include <cstring>

namespace roamer::bag {

namespace {

constexpr uint64_t kMaxEmptyElements = 1u << 20;  // elements of zero wire size a sequence may claim

size_t MinWireSize(const MessageSchema& schema, WireFormat wire, const FieldDef& f, int depth = 0);

size_t MinStructSize(const MessageSchema& schema, WireFormat wire, const std::string& type, int depth) {
  const MessageDef* d = schema.Find(type);
  if (d == nullptr || depth > 32) return 0;
  size_t n = 0;
  for (const FieldDef& f : d->fields) n += MinWireSize(schema, wire, f, depth + 1);
  return n;
}

// Smallest number of bytes one element of the field's base type takes (alignment ignored).
size_t MinElementSize(const MessageSchema& schema, WireFormat wire, const FieldDef& f, int depth) {
  if (f.primitive == Primitive::kString) return 4;
  if (f.primitive != Primitive::kNone) return PrimitiveSize(f.primitive);
  return MinStructSize(schema, wire, f.type, depth);
}

size_t MinWireSize(const MessageSchema& schema, WireFormat wire, const FieldDef& f, int depth) {
  if (!f.is_array) return MinElementSize(schema, wire, f, depth);
  if (f.is_fixed_array) return f.fixed_size * MinElementSize(schema, wire, f, depth);
  return 4;
}

class Decoder {
 public:
  Decoder(const MessageSchema& s, WireFormat w, const uint8_t* d, size_t n, size_t origin)
      : schema_(s), wire_(w), data_(d), size_(n), pos_(origin), origin_(origin) {}

  bool Struct(const std::string& type, const std::string& path, Value* out) {
    const MessageDef* def = schema_.Find(type);
    if (def == nullptr) return Fail(path, "unknown type " + type);
    out->kind = Value::Kind::kStruct;
    out->fields.reserve(def->fields.size());
    for (const FieldDef& f : def->fields) {
      out->fields.emplace_back(f.name, Value{});
      if (!Field(f, path.empty() ? f.name : path + "." + f.name, &out->fields.back().second)) return false;
    }
    return true;
  }

  size_t pos() const { return pos_; }
  const std::string& error() const { return error_; }

 private:
  bool Fail(const std::string& path, const std::string& why) {
    error_ = "field '" + path + "' at byte " + std::to_string(pos_) + ": " + why;
    return false;
  }
  bool Align(size_t n, const std::string& path) {
    if (wire_ != WireFormat::kCdr || n <= 1) return true;
    const size_t rel = (pos_ - origin_) % n;
    if (rel == 0) return true;
    const size_t pad = n - rel;
    if (size_ - pos_ < pad) return Fail(path, "message ends in alignment padding");
    pos_ += pad;
    return true;
  }
  bool Take(size_t n, const std::string& path, const uint8_t** p) {
    if (size_ - pos_ < n)
      return Fail(path, "needs " + std::to_string(n) + " bytes, " + std::to_string(size_ - pos_) + " left (truncated message)");
    *p = data_ + pos_;
    pos_ += n;
    return true;
  }
  template <typename T>
  bool Read(const std::string& path, T* v) {
    if (!Align(sizeof(T), path)) return false;
    const uint8_t* p = nullptr;
    if (!Take(sizeof(T), path, &p)) return false;
    std::memcpy(v, p, sizeof(T));  // wire and host little-endian (x86-64, arm64: the targets)
    return true;
  }
  bool Count(const std::string& path, size_t min_element, uint32_t* n) {
    if (!Read(path, n)) return false;
    const uint64_t left = size_ - pos_;
    const uint64_t cap = min_element == 0 ? kMaxEmptyElements : left / min_element;
    if (*n > cap)
      return Fail(path, "count " + std::to_string(*n) + " exceeds what the " + std::to_string(left) +
                            " remaining bytes can hold");
    return true;
  }

  bool Scalar(const FieldDef& f, const std::string& path, Value* out) {
    switch (f.primitive) {
      case Primitive::kBool: { uint8_t v; if (!Read(path, &v)) return false; *out = Value::Bool(v != 0); return true; }
      case Primitive::kInt8: { int8_t v; if (!Read(path, &v)) return false; *out = Value::Int(v); return true; }
      case Primitive::kUint8: { uint8_t v; if (!Read(path, &v)) return false; *out = Value::Uint(v); return true; }
      case Primitive::kInt16: { int16_t v; if (!Read(path, &v)) return false; *out = Value::Int(v); return true; }
      case Primitive::kUint16: { uint16_t v; if (!Read(path, &v)) return false; *out = Value::Uint(v); return true; }
      case Primitive::kInt32: { int32_t v; if (!Read(path, &v)) return false; *out = Value::Int(v); return true; }
      case Primitive::kUint32: { uint32_t v; if (!Read(path, &v)) return false; *out = Value::Uint(v); return true; }
      case Primitive::kInt64: { int64_t v; if (!Read(path, &v)) return false; *out = Value::Int(v); return true; }
      case Primitive::kUint64: { uint64_t v; if (!Read(path, &v)) return false; *out = Value::Uint(v); return true; }
      case Primitive::kFloat32: { float v; if (!Read(path, &v)) return false; *out = Value::Float(v); return true; }
      case Primitive::kFloat64: { double v; if (!Read(path, &v)) return false; *out = Value::Float(v); return true; }
      case Primitive::kRos1Time: {
        uint32_t sec, nsec;
        if (!Read(path, &sec) || !Read(path, &nsec)) return false;
        *out = Value::Struct();
        out->Set("sec", Value::Uint(sec)).Set("nsec", Value::Uint(nsec));
        return true;
      }
      case Primitive::kRos1Duration: {
        int32_t sec, nsec;
        if (!Read(path, &sec) || !Read(path, &nsec)) return false;
        *out = Value::Struct();
        out->Set("sec", Value::Int(sec)).Set("nsec", Value::Int(nsec));
        return true;
      }
      case Primitive::kString: {
        uint32_t n = 0;
        if (!Count(path, 1, &n)) return false;
        const uint8_t* p = nullptr;
        if (!Take(n, path, &p)) return false;
        size_t len = n;
        if (wire_ == WireFormat::kCdr) {
          if (n == 0 || p[n - 1] != 0) return Fail(path, "CDR string without its terminating NUL");
          len = n - 1;
        }
        *out = Value::Str(std::string(reinterpret_cast<const char*>(p), len));
        return true;
      }
      case Primitive::kNone: break;
    }
    return Struct(f.type, path, out);
  }

  bool Field(const FieldDef& f, const std::string& path, Value* out) {
    if (!f.is_array) return Scalar(f, path, out);
    uint32_t n = f.fixed_size;
    if (!f.is_fixed_array) {
      if (!Count(path, MinElementSize(schema_, wire_, f, 0), &n)) return false;
      if (f.upper_bound != 0 && n > f.upper_bound)
        return Fail(path, "count " + std::to_string(n) + " above the bound " + std::to_string(f.upper_bound));
    }
    if (f.primitive == Primitive::kUint8 || f.primitive == Primitive::kInt8) {
      const uint8_t* p = nullptr;
      if (!Take(n, path, &p)) return false;
      *out = Value::Bytes(std::string(reinterpret_cast<const char*>(p), n));
      return true;
    }
    out->kind = Value::Kind::kArray;
    out->items.resize(n);
    for (uint32_t k = 0; k < n; ++k)
      if (!Scalar(f, path + "[" + std::to_string(k) + "]", &out->items[k])) return false;
    return true;
  }

  const MessageSchema& schema_;
  WireFormat wire_;
  const uint8_t* data_;
  size_t size_;
  size_t pos_;
  size_t origin_;
  std::string error_;
};

class Encoder {
 public:
  Encoder(const MessageSchema& s, WireFormat w, std::vector<uint8_t>* out) : schema_(s), wire_(w), out_(out) {
    origin_ = out_->size();
  }
  void SetOrigin(size_t o) { origin_ = o; }

  bool Struct(const std::string& type, const Value* v, const std::string& path) {
    const MessageDef* def = schema_.Find(type);
    if (def == nullptr) return Fail(path, "unknown type " + type);
    if (v != nullptr && v->kind != Value::Kind::kStruct) return Fail(path, "expected a message");
    for (const FieldDef& f : def->fields) {
      const Value* fv = nullptr;
      if (v != nullptr)
        for (const auto& [name, x] : v->fields)
          if (name == f.name) fv = &x;
      if (!Field(f, fv, path.empty() ? f.name : path + "." + f.name)) return false;
    }
    return true;
  }
  const std::string& error() const { return error_; }

 private:
  bool Fail(const std::string& path, const std::string& why) {
    error_ = "field '" + path + "': " + why;
    return false;
  }
  void Align(size_t n) {
    if (wire_ != WireFormat::kCdr || n <= 1) return;
    while ((out_->size() - origin_) % n != 0) out_->push_back(0);
  }
  template <typename T>
  void Put(T v) {
    Align(sizeof(T));
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    out_->insert(out_->end(), p, p + sizeof(T));
  }
  bool Num(const Value* v, const std::string& path, double* d, int64_t* i, uint64_t* u) {
    *d = 0;
    *i = 0;
    *u = 0;
    if (v == nullptr) return true;
    switch (v->kind) {
      case Value::Kind::kFloat: {
        // A float converts to an integer only where it is representable (outside that the cast is
        // undefined); a negative one wraps into the unsigned field as a negative integer does.
        const double f = v->f;
        *d = f;
        const bool in_i64 = f >= -9223372036854775808.0 && f < 9223372036854775808.0;
        *i = in_i64 ? static_cast<int64_t>(f) : 0;
        *u = (f >= 0.0 && f < 18446744073709551616.0) ? static_cast<uint64_t>(f)
                                                      : static_cast<uint64_t>(*i);
        return true;
      }
      case Value::Kind::kInt: *d = static_cast<double>(v->i); *i = v->i; *u = static_cast<uint64_t>(v->i); return true;
      case Value::Kind::kUint:
      case Value::Kind::kBool: *d = static_cast<double>(v->u); *i = static_cast<int64_t>(v->u); *u = v->u; return true;
      default: return Fail(path, "expected a number");
    }
  }
  bool Scalar(const FieldDef& f, const Value* v, const std::string& path) {
    double d;
    int64_t i;
    uint64_t u;
    switch (f.primitive) {
      case Primitive::kBool: if (!Num(v, path, &d, &i, &u)) return false; Put<uint8_t>(u != 0); return true;
      case Primitive::kInt8: if (!Num(v, path, &d, &i, &u)) return false; Put<int8_t>(static_cast<int8_t>(i)); return true;
      case Primitive::kUint8: if (!Num(v, path, &d, &i, &u)) return false; Put<uint8_t>(static_cast<uint8_t>(u)); return true;
      case Primitive::kInt16: if (!Num(v, path, &d, &i, &u)) return false; Put<int16_t>(static_cast<int16_t>(i)); return true;
      case Primitive::kUint16: if (!Num(v, path, &d, &i, &u)) return false; Put<uint16_t>(static_cast<uint16_t>(u)); return true;
      case Primitive::kInt32: if (!Num(v, path, &d, &i, &u)) return false; Put<int32_t>(static_cast<int32_t>(i)); return true;
      case Primitive::kUint32: if (!Num(v, path, &d, &i, &u)) return false; Put<uint32_t>(static_cast<uint32_t>(u)); return true;
      case Primitive::kInt64: if (!Num(v, path, &d, &i, &u)) return false; Put<int64_t>(i); return true;
      case Primitive::kUint64: if (!Num(v, path, &d, &i, &u)) return false; Put<uint64_t>(u); return true;
      case Primitive::kFloat32: if (!Num(v, path, &d, &i, &u)) return false; Put<float>(static_cast<float>(d)); return true;
      case Primitive::kFloat64: if (!Num(v, path, &d, &i, &u)) return false; Put<double>(d); return true;
      case Primitive::kRos1Time:
      case Primitive::kRos1Duration: {
        const Value* sec = v ? v->Get("sec") : nullptr;
        const Value* nsec = v ? v->Get("nsec") : nullptr;
        if (!Num(sec, path + ".sec", &d, &i, &u)) return false;
        const int64_t s = i;
        if (!Num(nsec, path + ".nsec", &d, &i, &u)) return false;
        Put<uint32_t>(static_cast<uint32_t>(s));
        Put<uint32_t>(static_cast<uint32_t>(i));
        return true;
      }
      case Primitive::kString: {
        if (v != nullptr && v->kind != Value::Kind::kString) return Fail(path, "expected a string");
        const std::string& s = v ? v->s : empty_;
        Put<uint32_t>(static_cast<uint32_t>(s.size() + (wire_ == WireFormat::kCdr ? 1 : 0)));
        out_->insert(out_->end(), s.begin(), s.end());
        if (wire_ == WireFormat::kCdr) out_->push_back(0);
        return true;
      }
      case Primitive::kNone: break;
    }
    return Struct(f.type, v, path);
  }
  bool Field(const FieldDef& f, const Value* v, const std::string& path) {
    if (!f.is_array) return Scalar(f, v, path);
    const bool bytes = f.primitive == Primitive::kUint8 || f.primitive == Primitive::kInt8;
    size_t n = 0;
    if (v != nullptr) {
      if (bytes && v->kind == Value::Kind::kBytes) n = v->s.size();
      else if (v->kind == Value::Kind::kArray) n = v->items.size();
      else return Fail(path, "expected an array");
    }
    if (f.is_fixed_array) {
      if (v != nullptr && n != f.fixed_size)
        return Fail(path, "fixed array of " + std::to_string(f.fixed_size) + " given " + std::to_string(n) + " elements");
      n = f.fixed_size;
    } else {
      if (f.upper_bound != 0 && n > f.upper_bound) return Fail(path, "more elements than the bound");
      Put<uint32_t>(static_cast<uint32_t>(n));
    }
    if (bytes && v != nullptr && v->kind == Value::Kind::kBytes) {
      out_->insert(out_->end(), v->s.begin(), v->s.end());
      return true;
    }
    for (size_t k = 0; k < n; ++k)
      if (!Scalar(f, v ? &v->items[k] : nullptr, path + "[" + std::to_string(k) + "]")) return false;
    return true;
  }

  const MessageSchema& schema_;
  WireFormat wire_;
  std::vector<uint8_t>* out_;
  size_t origin_ = 0;
  std::string error_;
  const std::string empty_;
};

}  // namespace

const Value* Value::Get(const std::string& path) const {
  const Value* cur = this;
  size_t start = 0;
  while (cur != nullptr && start <= path.size()) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const Value* next = nullptr;
    if (cur->kind == Kind::kStruct)
      for (const auto& [name, v] : cur->fields)
        if (name == key) next = &v;
    cur = next;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return cur;
}

bool Value::AsDouble(double* out) const {
  switch (kind) {
    case Kind::kFloat: *out = f; return true;
    case Kind::kInt: *out = static_cast<double>(i); return true;
    case Kind::kUint:
    case Kind::kBool: *out = static_cast<double>(u); return true;
    default: return false;
  }
}

bool Value::AsInt(int64_t* out) const {
  switch (kind) {
    case Kind::kInt: *out = i; return true;
    case Kind::kUint:
    case Kind::kBool: *out = static_cast<int64_t>(u); return true;
    default: return false;
  }
}

Value& Value::Set(const std::string& name, Value v) {
  kind = Kind::kStruct;
  fields.emplace_back(name, std::move(v));
  return *this;
}

Result<Value> DecodeMessage(const MessageSchema& schema, WireFormat wire, const uint8_t* data, size_t size) {
  using R = Result<Value>;
  size_t origin = 0;
  if (wire == WireFormat::kCdr) {
    if (size < 4) return R::Error("CDR message shorter than its 4-byte encapsulation header");
    if (data[0] != 0x00 || data[1] != 0x01)
      return R::Error("CDR encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
                      " is not little-endian plain CDR (0,1)");
    origin = 4;
  }
  Decoder d(schema, wire, data, size, origin);
  Value v;
  if (!d.Struct(schema.top(), "", &v)) return R::Error(schema.top() + ": " + d.error());
  const size_t left = size - d.pos();
  if (left > (wire == WireFormat::kCdr ? 3u : 0u))
    return R::Error(schema.top() + ": " + std::to_string(left) + " bytes left after the last field (wrong definition?)");
  return R::Ok(std::move(v));
}

Status EncodeMessage(const MessageSchema& schema, WireFormat wire, const Value& v, std::vector<uint8_t>* out) {
  out->clear();
  if (wire == WireFormat::kCdr) out->insert(out->end(), {0x00, 0x01, 0x00, 0x00});
  Encoder e(schema, wire, out);
  e.SetOrigin(wire == WireFormat::kCdr ? 4 : 0);
  if (!e.Struct(schema.top(), &v, "")) return Status::Error(schema.top() + ": " + e.error());
  return Status::Ok();
}

}  // namespace roamer::bag

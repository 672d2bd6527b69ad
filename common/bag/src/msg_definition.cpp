#include "roamer/bag/msg_definition.h"

#include <cctype>
#include <functional>
#include <sstream>

namespace roamer::bag {

namespace {

struct RawField {
  std::string type;  // as written, array suffix included
  std::string name;
  int line = 0;
};
struct RawDef {
  std::string name;
  std::vector<RawField> fields;
};

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string Package(const std::string& type) {
  const size_t slash = type.find('/');
  return slash == std::string::npos ? "" : type.substr(0, slash);
}
std::string ShortName(const std::string& type) {
  const size_t slash = type.rfind('/');
  return slash == std::string::npos ? type : type.substr(slash + 1);
}

bool PrimitiveOf(const std::string& t, Dialect d, Primitive* p) {
  static const std::map<std::string, Primitive> kCommon = {
      {"bool", Primitive::kBool},       {"int8", Primitive::kInt8},       {"uint8", Primitive::kUint8},
      {"byte", Primitive::kUint8},      {"char", Primitive::kUint8},      {"int16", Primitive::kInt16},
      {"uint16", Primitive::kUint16},   {"int32", Primitive::kInt32},     {"uint32", Primitive::kUint32},
      {"int64", Primitive::kInt64},     {"uint64", Primitive::kUint64},   {"float32", Primitive::kFloat32},
      {"float64", Primitive::kFloat64}, {"string", Primitive::kString},   {"wstring", Primitive::kString},
  };
  auto it = kCommon.find(t);
  if (it != kCommon.end()) {
    // ROS 1 `byte` is int8 and `char` uint8; ROS 2 maps both to an octet. The difference only
    // matters for sign, which no field this project reads depends on.
    if (d == Dialect::kRos1 && t == "byte") *p = Primitive::kInt8;
    else *p = it->second;
    return true;
  }
  if (t.rfind("string<=", 0) == 0 || t.rfind("wstring<=", 0) == 0) {
    *p = Primitive::kString;
    return true;
  }
  if (d == Dialect::kRos1 && t == "time") {
    *p = Primitive::kRos1Time;
    return true;
  }
  if (d == Dialect::kRos1 && t == "duration") {
    *p = Primitive::kRos1Duration;
    return true;
  }
  return false;
}

// Definitions a ROS 2 writer may leave out because every ROS 2 system has them.
const char* BuiltinText(const std::string& type) {
  if (type == "builtin_interfaces/Time") return "int32 sec\nuint32 nanosec\n";
  if (type == "builtin_interfaces/Duration") return "int32 sec\nuint32 nanosec\n";
  return nullptr;
}

Status ParseBlocks(const std::string& top, const std::string& text, std::vector<RawDef>* defs) {
  std::istringstream in(text);
  std::string line;
  RawDef cur;
  cur.name = top;
  int n = 0;
  bool expect_msg_line = false;
  while (std::getline(in, line)) {
    ++n;
    const size_t hash = line.find('#');
    std::string t = Trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (t.empty()) continue;
    if (t.find_first_not_of('=') == std::string::npos && t.size() >= 3) {
      defs->push_back(std::move(cur));
      cur = RawDef{};
      expect_msg_line = true;
      continue;
    }
    if (expect_msg_line) {
      if (t.rfind("MSG:", 0) != 0)
        return Status::Error("definition line " + std::to_string(n) + ": expected 'MSG: pkg/Type' after '===', got '" + t + "'");
      cur.name = NormalizeTypeName(Trim(t.substr(4)));
      expect_msg_line = false;
      continue;
    }
    // TYPE NAME [DEFAULT] or TYPE NAME=VALUE
    std::istringstream ls(t);
    RawField f;
    f.line = n;
    ls >> f.type;
    std::string rest;
    std::getline(ls, rest);
    rest = Trim(rest);
    if (rest.empty())
      return Status::Error("definition line " + std::to_string(n) + " of " + cur.name + ": '" + t + "' has no field name");
    const size_t eq = rest.find('=');
    const size_t sp = rest.find_first_of(" \t");
    if (eq != std::string::npos && (sp == std::string::npos || eq < sp)) continue;  // constant
    f.name = sp == std::string::npos ? rest : rest.substr(0, sp);
    if (f.name.empty() || !(std::isalpha(static_cast<unsigned char>(f.name[0]))))
      return Status::Error("definition line " + std::to_string(n) + " of " + cur.name + ": bad field name '" + f.name + "'");
    cur.fields.push_back(std::move(f));
  }
  if (expect_msg_line) return Status::Error("definition ends after '===' without 'MSG:' line");
  defs->push_back(std::move(cur));
  return Status::Ok();
}

}  // namespace

size_t PrimitiveSize(Primitive p) {
  switch (p) {
    case Primitive::kBool:
    case Primitive::kInt8:
    case Primitive::kUint8: return 1;
    case Primitive::kInt16:
    case Primitive::kUint16: return 2;
    case Primitive::kInt32:
    case Primitive::kUint32:
    case Primitive::kFloat32: return 4;
    case Primitive::kInt64:
    case Primitive::kUint64:
    case Primitive::kFloat64:
    case Primitive::kRos1Time:
    case Primitive::kRos1Duration: return 8;
    default: return 0;
  }
}

std::string NormalizeTypeName(const std::string& name) {
  const size_t a = name.find('/');
  if (a == std::string::npos) return name;
  const size_t b = name.find('/', a + 1);
  if (b == std::string::npos) return name;
  const std::string mid = name.substr(a + 1, b - a - 1);
  if (mid == "msg" || mid == "srv" || mid == "action") return name.substr(0, a) + name.substr(b);
  return name;
}

const MessageDef* MessageSchema::Find(const std::string& type) const {
  auto it = types_.find(type);
  return it == types_.end() ? nullptr : &it->second;
}

Result<MessageSchema> MessageSchema::Parse(const std::string& top_type, const std::string& text, Dialect dialect) {
  using R = Result<MessageSchema>;
  MessageSchema s;
  s.dialect_ = dialect;
  s.top_ = NormalizeTypeName(top_type);
  std::vector<RawDef> raw;
  if (Status st = ParseBlocks(s.top_, text, &raw); !st) return R::Error(s.top_ + ": " + st.reason);
  std::map<std::string, const RawDef*> by_name;
  for (const RawDef& d : raw)
    if (!by_name.emplace(d.name, &d).second) return R::Error(s.top_ + ": type " + d.name + " defined twice");
  std::vector<RawDef> builtins;
  builtins.reserve(2);
  for (const char* b : {"builtin_interfaces/Time", "builtin_interfaces/Duration"}) {
    if (by_name.count(b)) continue;
    std::vector<RawDef> one;
    (void)ParseBlocks(b, BuiltinText(b), &one);
    builtins.push_back(one.front());
  }
  for (const RawDef& d : builtins) by_name.emplace(d.name, &d);

  auto resolve = [&](const std::string& written, const std::string& owner, std::string* out) -> bool {
    std::string t = NormalizeTypeName(written);
    if (t == "Header") t = "std_msgs/Header";
    if (t.find('/') != std::string::npos) {
      if (!by_name.count(t)) return false;
      *out = t;
      return true;
    }
    const std::string local = Package(owner) + "/" + t;
    if (by_name.count(local)) {
      *out = local;
      return true;
    }
    std::string found;
    for (const auto& [name, d] : by_name)
      if (ShortName(name) == t) {
        if (!found.empty()) return false;  // ambiguous
        found = name;
      }
    if (found.empty()) return false;
    *out = found;
    return true;
  };

  for (const auto& [name, d] : by_name) {
    MessageDef md;
    md.name = name;
    for (const RawField& rf : d->fields) {
      FieldDef f;
      f.name = rf.name;
      std::string base = rf.type;
      const size_t br = base.find('[');
      if (br != std::string::npos) {
        const size_t close = base.find(']', br);
        if (close == std::string::npos || close != base.size() - 1)
          return R::Error(name + " line " + std::to_string(rf.line) + ": bad array type '" + rf.type + "'");
        const std::string inside = base.substr(br + 1, close - br - 1);
        base = base.substr(0, br);
        f.is_array = true;
        if (!inside.empty()) {
          const bool bounded = inside.rfind("<=", 0) == 0;
          const std::string digits = bounded ? inside.substr(2) : inside;
          if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
            return R::Error(name + " line " + std::to_string(rf.line) + ": bad array size in '" + rf.type + "'");
          const uint32_t v = static_cast<uint32_t>(std::stoul(digits));
          if (bounded) f.upper_bound = v;
          else {
            f.is_fixed_array = true;
            f.fixed_size = v;
          }
        }
      }
      if (!PrimitiveOf(base, dialect, &f.primitive)) {
        if (!resolve(base, name, &f.type))
          return R::Error(name + " line " + std::to_string(rf.line) + ": type '" + base + "' of field '" + rf.name +
                          "' is not defined in the schema (or ambiguous)");
      }
      md.fields.push_back(std::move(f));
    }
    s.types_.emplace(name, std::move(md));
  }
  if (!s.types_.count(s.top_)) return R::Error(s.top_ + ": top type missing");
  // Reject recursive definitions: the codec would never terminate on them.
  std::map<std::string, int> state;  // 1 visiting, 2 done
  std::string cycle;
  std::function<bool(const std::string&)> visit = [&](const std::string& t) -> bool {
    int& st = state[t];
    if (st == 2) return true;
    if (st == 1) {
      cycle = t;
      return false;
    }
    st = 1;
    for (const FieldDef& f : s.types_.at(t).fields)
      if (f.primitive == Primitive::kNone && !visit(f.type)) return false;
    state[t] = 2;
    return true;
  };
  if (!visit(s.top_)) return R::Error(s.top_ + ": recursive type " + cycle);
  return R::Ok(std::move(s));
}

}  // namespace roamer::bag

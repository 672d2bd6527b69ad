#include "roamer/config/param_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace roamer::config {

namespace {
/// Bound on any translation read as a pose [m]: extrinsics are metres, scenario poses kilometres.
constexpr double kMaxPoseTranslationM = 1e6;
}  // namespace

struct ParamReader::Shared {
  std::string origin;
  YAML::Node root;
  std::vector<std::pair<std::string, std::string>> effective;
  std::set<std::string> read;  // full keys read (including maps entered via Child)
};

namespace {

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

void CollectLeaves(const YAML::Node& n, const std::string& prefix, std::vector<std::string>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      CollectLeaves(kv.second, prefix.empty() ? k : prefix + "." + k, out);
    }
  } else {
    out->push_back(prefix);
  }
}

// yaml-cpp keeps both pairs of a repeated key in a map and its lookups return the first, so a
// file that sets a key twice would silently use one of them: walk the tree once at load.
void RejectDuplicateKeys(const YAML::Node& n, const std::string& prefix, const std::string& origin) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const std::string full = prefix.empty() ? k : prefix + "." + k;
      if (!seen.insert(k).second)
        throw ConfigError(origin + ": key '" + full + "': appears twice (line " +
                          std::to_string(kv.first.Mark().line + 1) + ")");
      RejectDuplicateKeys(kv.second, full, origin);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      RejectDuplicateKeys(n[i], prefix + "[" + std::to_string(i) + "]", origin);
  }
}

}  // namespace

ParamReader::ParamReader(std::shared_ptr<Shared> shared, std::string prefix)
    : shared_(std::move(shared)), prefix_(std::move(prefix)) {}
ParamReader::ParamReader(const ParamReader&) = default;
ParamReader& ParamReader::operator=(const ParamReader&) = default;
ParamReader::~ParamReader() = default;

ParamReader ParamReader::FromFile(const std::string& path) {
  auto shared = std::make_shared<Shared>();
  shared->origin = path;
  try {
    shared->root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
  if (!shared->root.IsMap()) throw ConfigError(path + ": top level must be a map");
  RejectDuplicateKeys(shared->root, "", path);
  return ParamReader(shared, "");
}

ParamReader ParamReader::FromString(const std::string& yaml, const std::string& origin) {
  auto shared = std::make_shared<Shared>();
  shared->origin = origin;
  try {
    shared->root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
  if (!shared->root.IsMap()) throw ConfigError(origin + ": top level must be a map");
  RejectDuplicateKeys(shared->root, "", origin);
  return ParamReader(shared, "");
}

std::string ParamReader::Full(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

const std::string& ParamReader::origin() const { return shared_->origin; }

void ParamReader::Fail(const std::string& key, const std::string& why) const {
  throw ConfigError(shared_->origin + ": key '" + Full(key) + "': " + why);
}

YAML::Node ParamReader::Lookup(const std::string& key, bool required) const {
  // yaml-cpp's operator[] on a const node does not insert; walk the dotted path from the root.
  YAML::Node n;
  n.reset(shared_->root);  // rebind, never assign: assignment would write into the tree
  for (const auto& part : Split(Full(key))) {
    if (!n.IsMap()) {
      if (required) Fail(key, "missing key");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    const YAML::Node& cn = n;
    YAML::Node next = cn[part];
    if (!next.IsDefined()) {
      if (required) Fail(key, "missing key");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    n.reset(next);
  }
  return n;
}

void ParamReader::Override(const std::string& key, const std::string& yaml_value) {
  YAML::Node value;
  try {
    value = YAML::Load(yaml_value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(shared_->origin + ": override '" + Full(key) + "': bad value '" + yaml_value + "'");
  }
  RejectDuplicateKeys(value, Full(key), shared_->origin + " (override)");
  const std::vector<std::string> parts = Split(Full(key));
  YAML::Node n;
  n.reset(shared_->root);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = n[parts[i]];  // non-const: creates missing maps
    if (next.IsDefined() && !next.IsMap() && !next.IsNull())
      throw ConfigError(shared_->origin + ": override '" + Full(key) + "': '" + parts[i] + "' is not a map");
    n.reset(next);
  }
  n[parts.back()] = value;
}

bool ParamReader::Has(const std::string& key) const {
  return Lookup(key, false).IsDefined();
}

void ParamReader::Note(const std::string& key, const std::string& value) const {
  shared_->effective.emplace_back(Full(key), value);
  shared_->read.insert(Full(key));
}

std::string ParamReader::ToText(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string ParamReader::ToText(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + ToText(v[i]);
  return s + "]";
}
std::string ParamReader::ToText(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}
std::string ParamReader::ToText(const Vec3& v) {
  return ToText(std::vector<double>{v.x(), v.y(), v.z()});
}
std::string ParamReader::ToText(const Pose3& T) {
  const Vec3 rpy = RollPitchYaw(T.R) * 180.0 / M_PI;
  return "translation_m " + ToText(T.p) + " rotation_rpy_deg " + ToText(rpy);
}

namespace {
template <typename T>
T Scalar(const ParamReader& r, const YAML::Node& n, const std::string& key, const char* what) {
  if (!n.IsScalar()) r.Fail(key, std::string("expected ") + what + ", got a " + (n.IsMap() ? "map" : "sequence"));
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    r.Fail(key, std::string("expected ") + what + ", got '" + n.Scalar() + "'");
  }
}
}  // namespace

void ParamReader::Get(const std::string& key, double* out) const {
  const double v = Scalar<double>(*this, Lookup(key, true), key, "a number");
  if (!std::isfinite(v)) Fail(key, "must be finite");
  *out = v;
  Note(key, ToText(v));
}
void ParamReader::Get(const std::string& key, float* out) const {
  double d;
  Get(key, &d);
  *out = static_cast<float>(d);
}
void ParamReader::Get(const std::string& key, int* out) const {
  *out = Scalar<int>(*this, Lookup(key, true), key, "an integer");
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, int64_t* out) const {
  *out = Scalar<int64_t>(*this, Lookup(key, true), key, "an integer");
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, uint32_t* out) const {
  const YAML::Node n = Lookup(key, true);
  const int64_t v = Scalar<int64_t>(*this, n, key, "a non-negative integer");
  if (v < 0 || v > 0xFFFFFFFFll) Fail(key, "expected a non-negative 32-bit integer, got '" + n.Scalar() + "'");
  *out = static_cast<uint32_t>(v);
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, uint64_t* out) const {
  const YAML::Node n = Lookup(key, true);
  const int64_t v = Scalar<int64_t>(*this, n, key, "a non-negative integer");
  if (v < 0) Fail(key, "expected a non-negative integer, got '" + n.Scalar() + "'");
  *out = static_cast<uint64_t>(v);
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, bool* out) const {
  *out = Scalar<bool>(*this, Lookup(key, true), key, "true or false");
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, std::string* out) const {
  *out = Scalar<std::string>(*this, Lookup(key, true), key, "a string");
  Note(key, ToText(*out));
}
void ParamReader::Get(const std::string& key, std::vector<double>* out) const {
  const YAML::Node n = Lookup(key, true);
  if (!n.IsSequence()) Fail(key, "expected a sequence of numbers");
  std::vector<double> v;
  for (size_t i = 0; i < n.size(); ++i) {
    double x = 0.0;
    try {
      x = n[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(x)) Fail(key, "element " + std::to_string(i) + " must be finite, got '" + n[i].Scalar() + "'");
    v.push_back(x);
  }
  *out = v;
  Note(key, ToText(v));
}
void ParamReader::Get(const std::string& key, std::vector<std::string>* out) const {
  const YAML::Node n = Lookup(key, true);
  if (!n.IsSequence()) Fail(key, "expected a sequence of strings");
  std::vector<std::string> v;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) Fail(key, "element " + std::to_string(i) + " is not a string");
    v.push_back(n[i].Scalar());
  }
  *out = v;
  Note(key, ToText(v));
}
void ParamReader::Get(const std::string& key, Vec3* out) const {
  std::vector<double> v;
  Get(key, &v);
  if (v.size() != 3) Fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
  *out = Vec3(v[0], v[1], v[2]);
}
void ParamReader::GetDegrees(const std::string& key, double* out_rad) const {
  double deg;
  Get(key, &deg);
  *out_rad = deg * M_PI / 180.0;
}
void ParamReader::GetDegreesOr(const std::string& key, double* out_rad) const {
  if (Has(key)) {
    GetDegrees(key, out_rad);
  } else {
    Note(key, ToText(*out_rad * 180.0 / M_PI) + " (default)");
  }
}
void ParamReader::Get(const std::string& key, Pose3* out) const {
  ParamReader c = Child(key);
  Vec3 t;
  c.Get("translation_m", &t);
  // Finite is checked by Get; a sensor mount or a scenario pose is still on this planet.
  if (t.cwiseAbs().maxCoeff() > kMaxPoseTranslationM)
    c.Fail("translation_m", "each component must be within ±" + ToText(kMaxPoseTranslationM) + " m");
  Pose3 T;
  T.p = t;
  if (c.Has("rotation_rpy_deg")) {
    Vec3 rpy;
    c.Get("rotation_rpy_deg", &rpy);
    if (rpy.cwiseAbs().maxCoeff() > 360.0) c.Fail("rotation_rpy_deg", "each angle must be within ±360 deg");
    rpy *= M_PI / 180.0;
    T.R = FromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  } else if (c.Has("rotation_quat_wxyz")) {
    std::vector<double> q;
    c.Get("rotation_quat_wxyz", &q);
    if (q.size() != 4) c.Fail("rotation_quat_wxyz", "expected 4 numbers");
    Quat qq(q[0], q[1], q[2], q[3]);
    if (std::abs(qq.norm() - 1.0) > 1e-6)
      c.Fail("rotation_quat_wxyz", "quaternion is not unit (norm " + ToText(qq.norm()) + ")");
    T.R = qq.normalized().toRotationMatrix();
  } else {
    c.Fail("rotation_rpy_deg", "missing key (or rotation_quat_wxyz)");
  }
  *out = T;
}

ParamReader ParamReader::Child(const std::string& key) const {
  const YAML::Node n = Lookup(key, true);
  if (!n.IsMap()) Fail(key, "expected a map");
  return ParamReader(shared_, Full(key));
}

void ParamReader::Finish() const {
  std::vector<std::string> leaves;
  CollectLeaves(shared_->root, "", &leaves);
  std::string unknown;
  for (const auto& l : leaves) {
    if (!shared_->read.count(l)) unknown += (unknown.empty() ? "" : ", ") + l;
  }
  if (!unknown.empty()) throw ConfigError(shared_->origin + ": unknown key(s): " + unknown);
}

std::vector<std::pair<std::string, std::string>> ParamReader::Effective() const {
  return shared_->effective;
}

std::string DirOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string ResolvePath(const std::string& base_dir, const std::string& p) {
  if (p.empty() || p[0] == '/' || base_dir.empty()) return p;
  return base_dir + "/" + p;
}

std::string FormatEffective(const ParamReader& r) {
  std::ostringstream os;
  for (const auto& [k, v] : r.Effective()) os << "  " << k << " = " << v << "\n";
  return os.str();
}

}  // namespace roamer::config

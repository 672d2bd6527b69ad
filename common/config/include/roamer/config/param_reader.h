#pragma once
// ParamReader: strict YAML → Params filling with one clear error line per problem.
//
//   auto r = ParamReader::FromFile("config/radar_driver.yaml");   // throws ConfigError
//   r.Get("cfar.pfa", &p.cfar.pfa);            // required key
//   r.GetOr("cfar.guard_range", &p.guard);     // optional, keeps the in-class default
//   r.Finish();                                // unknown (never read) keys are an error too
//   for (auto& [k, v] : r.Effective()) log(k, v);
//
// Errors read: "<file>: key 'cfar.pfa': expected a number, got 'abc'" (or "missing key").
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "roamer/core/lie.h"

namespace YAML {
class Node;
}

namespace roamer::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamReader {
 public:
  /// Loads a file; throws ConfigError naming the file on I/O or syntax errors.
  static ParamReader FromFile(const std::string& path);
  /// Parses a YAML string; `origin` names it in errors.
  static ParamReader FromString(const std::string& yaml, const std::string& origin);

  ParamReader(const ParamReader&);
  ParamReader& operator=(const ParamReader&);
  ~ParamReader();

  /// Overrides (or adds) one value before any Get: `key` dotted, `yaml_value` parsed as YAML
  /// ("3", "true", "[1, 2]", "text"). Used for `--set key=value` on service command lines.
  void Override(const std::string& key, const std::string& yaml_value);

  bool Has(const std::string& key) const;
  /// Required scalars. Keys are dotted paths relative to this reader's prefix.
  void Get(const std::string& key, double* out) const;
  void Get(const std::string& key, float* out) const;
  void Get(const std::string& key, int* out) const;
  void Get(const std::string& key, int64_t* out) const;
  void Get(const std::string& key, uint32_t* out) const;
  void Get(const std::string& key, uint64_t* out) const;  ///< a non-negative integer up to 2^63 - 1
  void Get(const std::string& key, bool* out) const;
  void Get(const std::string& key, std::string* out) const;
  void Get(const std::string& key, std::vector<double>* out) const;
  void Get(const std::string& key, std::vector<std::string>* out) const;
  /// [x, y, z]
  void Get(const std::string& key, Vec3* out) const;
  /// Angle given in degrees in the file (key ends in _deg), stored in radians.
  void GetDegrees(const std::string& key, double* out_rad) const;
  /// Pose: {translation_m: [x,y,z], rotation_rpy_deg: [r,p,y]} or {..., rotation_quat_wxyz: [...]}.
  void Get(const std::string& key, Pose3* out) const;

  /// Optional variants: leave *out untouched if the key is absent (its default is logged).
  template <typename T>
  void GetOr(const std::string& key, T* out) const {
    if (Has(key)) Get(key, out); else NoteDefault(key, *out);
  }
  void GetDegreesOr(const std::string& key, double* out_rad) const;

  /// A reader rooted at a sub-map (which must exist).
  ParamReader Child(const std::string& key) const;

  /// Throws ConfigError listing keys present in the file that no Get() read.
  void Finish() const;
  /// Throws ConfigError "<file>: key '<key>': <why>" (for validation failures of a value).
  [[noreturn]] void Fail(const std::string& key, const std::string& why) const;

  /// Effective values (file or default), in read order: "key" → "value".
  std::vector<std::pair<std::string, std::string>> Effective() const;
  const std::string& origin() const;

 private:
  struct Shared;
  ParamReader(std::shared_ptr<Shared> shared, std::string prefix);
  YAML::Node Lookup(const std::string& key, bool required) const;
  void Note(const std::string& key, const std::string& value) const;
  template <typename T>
  void NoteDefault(const std::string& key, const T& v) const { Note(key, ToText(v) + " (default)"); }
  static std::string ToText(double v);
  static std::string ToText(float v) { return ToText(static_cast<double>(v)); }
  static std::string ToText(int v) { return std::to_string(v); }
  static std::string ToText(int64_t v) { return std::to_string(v); }
  static std::string ToText(uint32_t v) { return std::to_string(v); }
  static std::string ToText(uint64_t v) { return std::to_string(v); }
  static std::string ToText(bool v) { return v ? "true" : "false"; }
  static std::string ToText(const std::string& v) { return "'" + v + "'"; }
  static std::string ToText(const std::vector<double>& v);
  static std::string ToText(const std::vector<std::string>& v);
  static std::string ToText(const Vec3& v);
  static std::string ToText(const Pose3& v);
  std::string Full(const std::string& key) const;

  std::shared_ptr<Shared> shared_;
  std::string prefix_;
};

/// Formats effective values one per line ("  key = value") for start-up logs.
std::string FormatEffective(const ParamReader& r);

/// The folder of a file path ("." for a bare name): a config file's relative paths (its dataset,
/// the vehicle file beside it) are relative to it.
std::string DirOf(const std::string& path);
/// `p` resolved against `base_dir`; an empty or absolute `p`, or an empty `base_dir`, unchanged.
std::string ResolvePath(const std::string& base_dir, const std::string& p);

}  // namespace roamer::config

#pragma once
// Each parameter of a Params struct described once: {key, member, unit, range, doc}; its default
// is the struct's in-class initialiser (read from a default-constructed struct when needed).
//
//   const ParamTable<FooParams>& FooParamTable() {
//     static const ParamTable<FooParams> t = {
//         ROAMER_PARAM(FooParams, period_s, "period_s", "s", Range::OpenClosed(0, 10), "publish period"),
//         ROAMER_PARAM(FooParams, mode, "mode", "", Range::Any(), "EnumNames<Mode> gives the choices"),
//     };
//     return t;
//   }
//   Status FooParams::Validate() const { return CheckRanges(FooParamTable(), *this); }
//
// One table drives the range checks of Validate (the core), the YAML loader
// (roamer/config/param_table_yaml.h), the effective values of --print-config and the configuration
// reference in the README (roamer_config_doc). Nothing here parses files. Adding a parameter is
// one member with its default plus one ROAMER_PARAM row.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "roamer/core/status.h"

namespace roamer {

/// Bounds of a numeric parameter. Open or closed at each end; ±∞ for none. NaN is never inside.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range Any() { return {}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool Bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
  bool Contains(double v) const {
    if (std::isnan(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// "(0, 10]", "[1, inf)", "" when unbounded.
  std::string Text() const {
    if (!Bounded()) return "";
    return std::string(lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + (hi_open ? ")" : "]");
  }
  static std::string Num(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }
};

/// The names of an enum's values, in one place: specialise with
///   template <> struct EnumNames<Mode> { static constexpr std::pair<Mode, const char*> kValues[] = {...}; };
template <class E>
struct EnumNames;

template <class E>
const char* EnumName(E v) {
  for (const auto& [value, name] : EnumNames<E>::kValues)
    if (value == v) return name;
  return "?";
}
template <class E>
bool EnumFromName(const std::string& text, E* out) {
  for (const auto& [value, name] : EnumNames<E>::kValues) {
    if (text == name) {
      *out = value;
      return true;
    }
  }
  return false;
}
/// "LI, RI, LRI"
template <class E>
std::string EnumChoices() {
  std::string s;
  for (const auto& [value, name] : EnumNames<E>::kValues) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

/// The names alone, in order (for a command line's choices).
template <class E>
std::vector<std::string> EnumNameList() {
  std::vector<std::string> v;
  for (const auto& [value, name] : EnumNames<E>::kValues) v.emplace_back(name);
  return v;
}

/// A member seen as text: an enum (its EnumNames) or a value with its own notation (a codec row,
/// e.g. a CAN id written in hex).
template <class P>
struct EnumRef {
  std::function<std::string(P&)> get;
  std::function<bool(P&, const std::string&)> set;  ///< false: not one of `choices`
  std::string choices;   ///< the reference's range column ("LI, RI, LRI")
  std::string expected;  ///< what a load failure says was expected ("one of LI, RI, LRI")
};

/// One row: the YAML key (dotted, relative to the Params' map), the C++ member path, the unit
/// ("" for none), the allowed range (numbers only) and a one-line description.
template <class P>
struct Param {
  using Ref = std::variant<std::function<double&(P&)>, std::function<float&(P&)>, std::function<int&(P&)>,
                           std::function<int64_t&(P&)>, std::function<uint32_t&(P&)>, std::function<uint64_t&(P&)>,
                           std::function<bool&(P&)>, std::function<std::string&(P&)>, EnumRef<P>>;
  std::string key;
  std::string member;
  std::string unit;
  Range range;
  std::string doc;
  Ref ref;
  bool required = false;  ///< the file must state it (the default is only a fallback for code)
};

template <class P>
using ParamTable = std::vector<Param<P>>;

template <class P, class F>
Param<P> MakeParam(std::string key, std::string member, std::string unit, Range range, std::string doc, F f) {
  using T = std::remove_reference_t<decltype(f(std::declval<P&>()))>;
  Param<P> row{std::move(key), std::move(member), std::move(unit), range, std::move(doc), {}, false};
  if constexpr (std::is_enum_v<T>) {
    row.ref = EnumRef<P>{[f](P& p) { return std::string(EnumName(f(p))); },
                         [f](P& p, const std::string& text) { return EnumFromName(text, &f(p)); },
                         EnumChoices<T>(), "one of " + EnumChoices<T>()};
  } else {
    row.ref = std::function<T&(P&)>(f);
  }
  return row;
}

/// A row of P for `member` (a member path such as `init.in_motion.window_s`).
#define ROAMER_PARAM(P, member, key, unit, range, doc)                                     \
  ::roamer::MakeParam<P>(key, #member, unit, range, doc,                                   \
                         [](P& p_) -> decltype(std::declval<P&>().member)& { return p_.member; })

/// A row whose value has its own text notation. `Codec` provides
///   static std::string Format(const T&);
///   static bool Parse(const std::string&, T*);   // false: not in the notation
///   static const char* Choices();                // the range column
///   static const char* Expected();               // "a CAN id (hex 0x.. or decimal) up to ..."
/// where T is the member's type; a range check beyond the notation belongs in Validate.
#define ROAMER_PARAM_CODEC(P, member, key, unit, doc, Codec)                              \
  ::roamer::MakeCodecParam<P, Codec>(key, #member, unit, doc,                             \
                                     [](P& p_) -> decltype(std::declval<P&>().member)& { return p_.member; })
template <class P, class Codec, class F>
Param<P> MakeCodecParam(std::string key, std::string member, std::string unit, std::string doc, F f) {
  Param<P> row{std::move(key), std::move(member), std::move(unit), Range::Any(), std::move(doc), {}, false};
  row.ref = EnumRef<P>{[f](P& p) { return Codec::Format(f(p)); },
                       [f](P& p, const std::string& text) { return Codec::Parse(text, &f(p)); },
                       Codec::Choices(), Codec::Expected()};
  return row;
}

/// An angle written in degrees in the file (its key ends in _deg) and kept in radians in the
/// struct; the conversion is ParamReader::GetDegrees' (deg * pi / 180). Its bounds are the
/// Params' Validate's (in radians).
struct DegreesCodec {
  static std::string Format(double rad) { return Range::Num(rad * 180.0 / M_PI); }
  static bool Parse(const std::string& text, double* rad) {
    char* end = nullptr;
    const double deg = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(deg)) return false;
    *rad = deg * M_PI / 180.0;
    return true;
  }
  static const char* Choices() { return "deg"; }
  static const char* Expected() { return "a finite angle in degrees"; }
};

/// The same, for a key every file must state.
#define ROAMER_PARAM_REQUIRED(P, member, key, unit, range, doc) \
  ::roamer::Required(ROAMER_PARAM(P, member, key, unit, range, doc))
template <class P>
Param<P> Required(Param<P> row) {
  row.required = true;
  return row;
}

/// The rows of a sub-struct's table as rows of its owner: keys get `key_prefix` ("init."), member
/// paths `member_prefix` ("init.").
template <class P, class S, class F>
void AppendNested(ParamTable<P>* out, const ParamTable<S>& sub, const std::string& key_prefix,
                  const std::string& member_prefix, F sub_of) {
  for (const Param<S>& s : sub) {
    Param<P> row{key_prefix + s.key, member_prefix + s.member, s.unit, s.range, s.doc, {}, s.required};
    std::visit(
        [&](const auto& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, EnumRef<S>>) {
            row.ref = EnumRef<P>{[ref, sub_of](P& p) { return ref.get(sub_of(p)); },
                                 [ref, sub_of](P& p, const std::string& t) { return ref.set(sub_of(p), t); },
                                 ref.choices, ref.expected};
          } else {
            using T = std::remove_reference_t<decltype(ref(std::declval<S&>()))>;
            row.ref = std::function<T&(P&)>([ref, sub_of](P& p) -> T& { return ref(sub_of(p)); });
          }
        },
        s.ref);
    out->push_back(std::move(row));
  }
}

/// The value of a row as text ("0.1", "true", "LRI", "'text'").
template <class P>
std::string ParamValueText(const Param<P>& row, const P& p) {
  P& m = const_cast<P&>(p);  // the accessors only read here
  return std::visit(
      [&](const auto& ref) -> std::string {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, EnumRef<P>>) {
          return ref.get(m);
        } else {
          using T = std::remove_reference_t<decltype(ref(m))>;
          const T& v = ref(m);
          if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
          else if constexpr (std::is_same_v<T, std::string>) return "'" + v + "'";
          else if constexpr (std::is_floating_point_v<T>) return Range::Num(v);
          else return std::to_string(v);
        }
      },
      row.ref);
}

/// The numeric value of a row (NaN for bool, text and enum rows).
template <class P>
double ParamNumber(const Param<P>& row, const P& p) {
  P& m = const_cast<P&>(p);  // the accessors only read here
  return std::visit(
      [&](const auto& ref) -> double {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, EnumRef<P>>) {
          return std::numeric_limits<double>::quiet_NaN();
        } else {
          using T = std::remove_reference_t<decltype(ref(m))>;
          if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) return static_cast<double>(ref(m));
          else return std::numeric_limits<double>::quiet_NaN();
        }
      },
      row.ref);
}

/// "must be in (0, 10] s, got 12"
template <class P>
std::string RangeViolation(const Param<P>& row, double v) {
  return "must be in " + row.range.Text() + (row.unit.empty() ? "" : " " + row.unit) + ", got " +
         Range::Num(v);
}

/// The first row whose value lies outside its range, as "key: must be in ..., got ...".
template <class P>
Status CheckRanges(const ParamTable<P>& table, const P& p) {
  for (const Param<P>& row : table) {
    if (!row.range.Bounded()) continue;
    const double v = ParamNumber(row, p);
    if (!row.range.Contains(v)) return Status::Error(row.key + ": " + RangeViolation(row, v));
  }
  return Status::Ok();
}

}  // namespace roamer

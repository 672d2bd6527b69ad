// ParamTable (roamer/core/param_table.h) through the strict reader (roamer/config/param_table_yaml.h):
// one row per parameter drives loading, ranges, enum names, required keys and the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "roamer/config/param_table_yaml.h"

namespace roamer {
namespace {

enum class Colour : uint8_t { kRed = 0, kGreen = 1 };

struct Inner {
  double gain = 2.0;
  float quality = 0.5f;
  Status Validate() const;
};

struct Outer {
  double period_s = 0.1;
  int count = 4;
  bool enabled = true;
  Colour colour = Colour::kGreen;
  double limit_m = 5.0;
  Inner inner;
  Status Validate() const;
};

}  // namespace

template <>
struct EnumNames<Colour> {
  static constexpr std::pair<Colour, const char*> kValues[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}};
};

namespace {

const ParamTable<Inner>& InnerTable() {
  static const ParamTable<Inner> t = {
      ROAMER_PARAM(Inner, gain, "gain", "", Range::OpenClosed(0, 10), "gain"),
      ROAMER_PARAM(Inner, quality, "quality", "", Range::Closed(0, 1), "quality"),
  };
  return t;
}

const ParamTable<Outer>& OuterTable() {
  static const ParamTable<Outer> t = [] {
    ParamTable<Outer> rows = {
        ROAMER_PARAM(Outer, period_s, "period_s", "s", Range::OpenClosed(0, 1), "publish period"),
        ROAMER_PARAM(Outer, count, "count", "", Range::Closed(1, 10), "how many"),
        ROAMER_PARAM(Outer, enabled, "enabled", "", Range::Any(), "on/off"),
        ROAMER_PARAM(Outer, colour, "colour", "", Range::Any(), "which colour"),
        ROAMER_PARAM_REQUIRED(Outer, limit_m, "limits.limit_m", "m", Range::Closed(0, 100), "a limit"),
    };
    AppendNested(&rows, InnerTable(), "inner.", "inner.", [](Outer& o) -> Inner& { return o.inner; });
    return rows;
  }();
  return t;
}

Status Inner::Validate() const { return CheckRanges(InnerTable(), *this); }
Status Outer::Validate() const {
  if (Status s = CheckRanges(OuterTable(), *this); !s) return s;
  if (count > 5 && !enabled) return Status::Error("count: must be <= 5 when disabled");
  return Status::Ok();
}

Outer Load(const std::string& yaml) {
  const auto r = config::ParamReader::FromString(yaml, "fixture");
  Outer o;
  config::LoadTable(r, OuterTable(), &o);
  config::ValidateOrFail(r, o);
  r.Finish();
  return o;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Load(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// GIVEN a file with some keys WHEN loaded THEN they are read, the others keep the in-class default.
TEST(ParamTable, LoadsKeysAndKeepsDefaults) {
  const Outer o = Load("period_s: 0.5\ncolour: red\nlimits: {limit_m: 7}\ninner: {quality: 0.25}\n");
  EXPECT_DOUBLE_EQ(o.period_s, 0.5);
  EXPECT_EQ(o.colour, Colour::kRed);
  EXPECT_DOUBLE_EQ(o.limit_m, 7.0);
  EXPECT_FLOAT_EQ(o.inner.quality, 0.25f);
  EXPECT_EQ(o.count, 4);
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.0);
}

// GIVEN bad values WHEN loaded THEN one error names the key and says why.
TEST(ParamTable, BadValuesNameTheKey) {
  EXPECT_EQ(ErrorOf("limits: {limit_m: 1}\n"), "");
  EXPECT_EQ(ErrorOf("period_s: 2\nlimits: {limit_m: 1}\n"),
            "fixture: key 'period_s': must be in (0, 1] s, got 2");
  EXPECT_NE(ErrorOf("period_s: 0\nlimits: {limit_m: 1}\n").find("key 'period_s'"), std::string::npos);
  EXPECT_EQ(ErrorOf("colour: blue\nlimits: {limit_m: 1}\n"),
            "fixture: key 'colour': expected one of red, green, got 'blue'");
  EXPECT_EQ(ErrorOf("inner: {gain: 11}\nlimits: {limit_m: 1}\n"),
            "fixture: key 'inner.gain': must be in (0, 10], got 11");
  EXPECT_EQ(ErrorOf("count: 4\n"), "fixture: key 'limits.limit_m': missing key");
  EXPECT_EQ(ErrorOf("count: 7\nenabled: false\nlimits: {limit_m: 1}\n"),
            "fixture: key 'count': must be <= 5 when disabled");
  EXPECT_NE(ErrorOf("limits: {limit_m: 1}\nbogus: 1\n").find("unknown key(s): bogus"), std::string::npos);
}

// GIVEN the struct's own Validate WHEN a value is out of range THEN the reason starts with its key.
TEST(ParamTable, CheckRangesNamesTheKey) {
  Outer o;
  EXPECT_TRUE(o.Validate());
  o.inner.quality = 1.5f;
  EXPECT_EQ(o.Validate().reason, "inner.quality: must be in [0, 1], got 1.5");
  o = Outer{};
  o.period_s = std::nan("");
  EXPECT_FALSE(o.Validate());
  EXPECT_TRUE(Inner{}.Validate());
  const Inner bad{11.0, 0.5f};
  EXPECT_EQ(bad.Validate().reason, "gain: must be in (0, 10], got 11");
}

// GIVEN the table WHEN rendered THEN each row states key, unit, range or choices, default, doc.
TEST(ParamTable, MarkdownReference) {
  const std::string md = config::MarkdownTable(OuterTable(), "x.");
  EXPECT_NE(md.find("| `x.period_s` | s | (0, 1] | 0.1 | publish period |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `x.colour` |  | red, green | green | which colour |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `x.limits.limit_m` | m | [0, 100] | required | a limit |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `x.inner.quality` |  | [0, 1] | 0.5 | quality |"), std::string::npos) << md;
}

// A codec row: a value with its own text notation, here an angle in degrees kept in radians and
// a count written as "none" or a number.
struct OptionalCountCodec {
  static std::string Format(const std::optional<int>& v) { return v ? std::to_string(*v) : "none"; }
  static bool Parse(const std::string& t, std::optional<int>* v) {
    if (t == "none") return v->reset(), true;
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) return false;
    *v = std::stoi(t);
    return true;
  }
  static const char* Choices() { return "none, 0 .."; }
  static const char* Expected() { return "none or a count"; }
};

struct Angles {
  double az_rad = 0.5 * M_PI / 180.0;
  std::optional<int> count;
  double lag_s = 0.0;
};

const ParamTable<Angles>& AnglesTable() {
  static const ParamTable<Angles> t = {
      ROAMER_PARAM_CODEC(Angles, az_rad, "az_deg", "deg", "azimuth", DegreesCodec),
      ROAMER_PARAM_CODEC(Angles, count, "count", "", "optional count", OptionalCountCodec),
      ROAMER_PARAM(Angles, lag_s, "lag_s", "s", Range::ClosedOpen(0, 1), "lag"),
  };
  return t;
}

// GIVEN codec rows WHEN loaded THEN the notation is converted, a bad text names the key with what
// was expected, and the default and the reference show the file's notation.
TEST(ParamTable, CodecRows) {
  auto load = [](const std::string& yaml) {
    const auto r = config::ParamReader::FromString(yaml, "fixture");
    Angles a;
    config::LoadTable(r, AnglesTable(), &a);
    r.Finish();
    return a;
  };
  const Angles a = load("az_deg: -40\ncount: 3\n");
  EXPECT_EQ(a.az_rad, -40.0 * M_PI / 180.0);  // the same arithmetic as ParamReader::GetDegrees
  ASSERT_TRUE(a.count.has_value());
  EXPECT_EQ(*a.count, 3);
  EXPECT_FALSE(load("count: none\n").count.has_value());
  try {
    load("count: -2\n");
    ADD_FAILURE() << "accepted a negative count";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "fixture: key 'count': expected none or a count, got '-2'");
  }
  EXPECT_THROW(load("az_deg: abc\n"), config::ConfigError);
  EXPECT_THROW(load("lag_s: 1\n"), config::ConfigError);  // [0, 1): 1 is outside
  EXPECT_NO_THROW(load("lag_s: 0\n"));
  const std::string md = config::MarkdownTable(AnglesTable(), "");
  EXPECT_NE(md.find("| `az_deg` | deg | deg | 0.5 | azimuth |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `count` |  | none, 0 .. | none | optional count |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `lag_s` | s | [0, 1) | 0 | lag |"), std::string::npos) << md;
}

}  // namespace
}  // namespace roamer

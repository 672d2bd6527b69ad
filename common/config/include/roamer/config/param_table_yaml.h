#pragma once
// A ParamTable (roamer/core/param_table.h) read through the strict ParamReader: every row's key
// is optional (the in-class default holds and is logged as such), numbers are checked against the
// row's range and enums against their names, each failure a ConfigError naming the key. Unknown
// keys are still the reader's Finish()'s business.
#include <string>
#include <type_traits>
#include <variant>

#include "roamer/config/param_reader.h"
#include "roamer/core/param_table.h"

namespace roamer::config {

template <class P>
void LoadTable(const ParamReader& r, const ParamTable<P>& table, P* p) {
  for (const Param<P>& row : table) {
    std::visit(
        [&](const auto& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, EnumRef<P>>) {
            std::string text = ref.get(*p);
            if (!row.required && !r.Has(row.key)) {
              r.GetOr(row.key, &text);  // records the default among the effective values
              return;
            }
            r.Get(row.key, &text);
            if (!ref.set(*p, text)) r.Fail(row.key, "expected " + ref.expected + ", got '" + text + "'");
          } else {
            if (row.required) r.Get(row.key, &ref(*p));
            else r.GetOr(row.key, &ref(*p));
            const double v = ParamNumber(row, *p);
            if (row.range.Bounded() && !row.range.Contains(v)) r.Fail(row.key, RangeViolation(row, v));
          }
        },
        row.ref);
  }
}

/// The Params' Validate() (ranges again, then the relations between keys), its failure thrown as
/// a ConfigError naming the key: reasons start with the table key ("lag_s: ...").
template <class P>
void ValidateOrFail(const ParamReader& r, const P& p) {
  if (Status s = p.Validate(); !s) {
    const size_t colon = s.reason.find(": ");
    if (colon == std::string::npos) r.Fail("", s.reason);
    r.Fail(s.reason.substr(0, colon), s.reason.substr(colon + 2));
  }
}

/// The configuration reference of one map as a Markdown table: key (with `prefix`), unit, range,
/// default (the in-class initialiser), description.
template <class P>
std::string MarkdownTable(const ParamTable<P>& table, const std::string& prefix) {
  const P defaults{};
  std::string s = "| key | unit | range | default | description |\n| --- | --- | --- | --- | --- |\n";
  // A required key's default is only what code gets without a file: the file must state it.
  for (const Param<P>& row : table) {
    std::string range = row.range.Text();
    if (const auto* e = std::get_if<EnumRef<P>>(&row.ref)) range = e->choices;
    std::string value = row.required ? "required" : ParamValueText(row, defaults);
    s += "| `" + prefix + row.key + "` | " + row.unit + " | " + range + " | " + value + " | " + row.doc + " |\n";
  }
  return s;
}

}  // namespace roamer::config

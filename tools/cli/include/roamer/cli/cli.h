#pragma once
// Command lines of the tools (CLI11). A tool is an options struct that CLI::App fills, a run
// object that takes the struct, and main() between them:
//
//   Options o;
//   CLI::App app{"what the tool does", "roamer_x"};
//   AddOptions(app, &o);
//   if (auto code = cli::Parse(app, argc, argv, /*usage_exit_code=*/2)) return *code;
//   return Run(o);
//
// Parse() prints --help on stdout and returns 0; a bad command line (unknown option, missing or
// extra value, a value of the wrong type or out of range) is one line "roamer_x: <what>" on stderr
// and the tool's usage exit code. Numbers are checked whole: "abc", "1x" or "" are errors, never 0.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

namespace roamer::cli {

/// std::nullopt: the command line is good, go on; else the exit code for main to return.
inline std::optional<int> Parse(CLI::App& app, int argc, char** argv, int usage_exit_code) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::fprintf(stderr, "%s: %s (see --help)\n", app.get_name().c_str(), e.what());
    return usage_exit_code;
  }
}

/// A finite number checked by `ok` (which says what it wants, e.g. "> 0"). CLI11's own number
/// checks (Range, PositiveNumber, ...) let nan and inf through and print their range as 300-digit
/// doubles, so the floating-point options of the tools use these.
inline CLI::Validator FiniteNumber(const std::string& want, bool (*ok)(double)) {
  return CLI::Validator(
      [want, ok](std::string& s) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(s, v)) return "expected a number, got '" + s + "'";
        if (!std::isfinite(v)) return "expected a finite number, got '" + s + "'";
        if (!ok(v)) return "expected a number " + want + ", got '" + s + "'";
        return {};
      },
      want.empty() ? "FINITE" : want);
}
inline const CLI::Validator kFinite = FiniteNumber("", [](double) { return true; });
inline const CLI::Validator kPositive = FiniteNumber("> 0", [](double v) { return v > 0.0; });
inline const CLI::Validator kNonNegative = FiniteNumber(">= 0", [](double v) { return v >= 0.0; });

/// A whole number written in decimal, without leading zeros. CLI11 converts integers with strtoll(…, 0), which reads
/// "010" as octal 8, "0x10" as 16 and, for unsigned types, "-1" as 2^64 − 1: every integer option
/// of the tools carries this check first (kUnsigned for unsigned types).
inline CLI::Validator DecimalInteger(bool allow_sign) {
  return CLI::Validator(
      [allow_sign](std::string& s) -> std::string {
        size_t i = (allow_sign && !s.empty() && s[0] == '-') ? 1 : 0;
        if (i == s.size()) return "expected a whole number, got '" + s + "'";
        const size_t first = i;
        for (; i < s.size(); ++i)
          if (s[i] < '0' || s[i] > '9') return "expected a whole decimal number, got '" + s + "'";
        if (s[first] == '0' && s.size() > first + 1)
          return "expected a whole decimal number without leading zeros, got '" + s + "'";
        return {};
      },
      allow_sign ? "INT" : "UINT");
}
inline const CLI::Validator kInteger = DecimalInteger(true);
inline const CLI::Validator kUnsigned = DecimalInteger(false);

/// A DDS domain id (Fast DDS accepts 0 … 232 with the default port mapping).
inline const CLI::Validator kDomainId = kUnsigned & CLI::Range(0, 232);

}  // namespace roamer::cli

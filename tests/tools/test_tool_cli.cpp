// Every tool's command line: typed, range-checked options. GIVEN a tool WHEN it is run with
// --help THEN it prints its options and exits 0; WHEN an option has a value of the wrong type or
// out of range THEN it exits with its usage code and one line names the option (a number is
// never silently read as 0, as atof/atoi did).
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "roamer/testing/child_process.h"

namespace {

using roamer::test::BuildPath;
using roamer::test::ChildProcess;

struct Case {
  std::string tool;               ///< path under the build tree
  std::vector<std::string> args;  ///< after argv[0]
  int exit_code;                  ///< expected exit status
  std::string expect;             ///< must appear in the output
};

std::string Log(const std::string& what) {
  return ::testing::TempDir() + "/tool_cli_" + std::to_string(::getpid()) + "_" + what + ".log";
}

std::string RunTool(const Case& c, int* status) {
  std::vector<std::string> argv{BuildPath(c.tool)};
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  ChildProcess p(argv, {}, Log(std::to_string(std::hash<std::string>{}(c.tool + ::testing::PrintToString(c.args)))));
  *status = p.Wait(30.0);
  return p.ReadLog();
}

const char* kOffline = "tools/offline/roamer_offline";
const char* kRadarOffline = "tools/offline/roamer_radar_offline";
const char* kRadarEval = "tools/offline/roamer_radar_eval";
const char* kEval = "tools/eval/roamer_eval";
const char* kSim = "tools/sim/roamer_sim";
const char* kBeamRender = "tools/beam_render/roamer_beam_render";
const char* kTopic = "tools/topic/roamer_topic";
const char* kRecord = "tools/record/roamer_record";
const char* kMcap = "tools/record/roamer_mcap";
const char* kStateLogger = "tools/demo/roamer_state_logger";
const char* kListener = "tools/examples/roamer_example_state_listener";

class ToolHelp : public ::testing::TestWithParam<Case> {};

TEST_P(ToolHelp, PrintsOptionsAndExitsZero) {
  int status = -1;
  const std::string out = RunTool(GetParam(), &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("Usage:"), std::string::npos) << out;
  EXPECT_NE(out.find(GetParam().expect), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(
    AllTools, ToolHelp,
    ::testing::Values(Case{kOffline, {"--help"}, 0, "--dropout"}, Case{kRadarOffline, {"--help"}, 0, "--threads"},
                      Case{kRadarEval, {"--help"}, 0, "--radar-log"}, Case{kEval, {"--help"}, 0, "--align"},
                      Case{kSim, {"--help"}, 0, "--stats-only"}, Case{kBeamRender, {"--help"}, 0, "--scale"},
                      Case{kTopic, {"--help"}, 0, "echo"}, Case{kTopic, {"echo", "--help"}, 0, "--count"},
                      Case{kRecord, {"--help"}, 0, "--duration"}, Case{kMcap, {"--help"}, 0, "replay"},
                      Case{kMcap, {"replay", "--help"}, 0, "--wait-subscribers"},
                      Case{kStateLogger, {"--help"}, 0, "--prefix"}, Case{kListener, {"--help"}, 0, "--seconds"}));

class ToolBadOption : public ::testing::TestWithParam<Case> {};

TEST_P(ToolBadOption, ExitsNonZeroNamingTheOption) {
  const Case& c = GetParam();
  int status = -1;
  const std::string out = RunTool(c, &status);
  EXPECT_EQ(status, c.exit_code) << out;
  EXPECT_NE(out.find(c.expect), std::string::npos) << out;
  // One clear line first, not a usage dump.
  EXPECT_EQ(out.find("Usage:"), std::string::npos) << out;
}

const std::vector<std::string> kOfflineBase = {"--dataset", "/nonexistent", "--out", "/nonexistent/out"};
std::vector<std::string> Offline(std::vector<std::string> more) {
  std::vector<std::string> v = kOfflineBase;
  v.insert(v.end(), more.begin(), more.end());
  return v;
}

INSTANTIATE_TEST_SUITE_P(
    Offline, ToolBadOption,
    ::testing::Values(Case{kOffline, Offline({"--dropout", "abc", "80"}), 1, "roamer_offline: --dropout"},
                      Case{kOffline, Offline({"--dropout", "50"}), 1, "--dropout"},
                      Case{kOffline, Offline({"--dropout", "80", "50"}), 1, "end 50 s is before start 80 s"},
                      Case{kOffline, Offline({"--radar-threads", "0"}), 1, "--radar-threads"},
                      Case{kOffline, Offline({"--radar-threads", "010"}), 1, "leading zeros"},
                      Case{kOffline, Offline({"--restart-at", "nan"}), 1, "finite"},
                      Case{kOffline, Offline({"--restart-gap", "1"}), 1, "--restart-at"},
                      Case{kOffline, Offline({"--mode", "LIR"}), 1, "--mode"},
                      Case{kOffline, Offline({"--set", "smoother.lag_s"}), 1, "expected smoother.key=value"},
                      Case{kOffline, {"--dataset", "/nonexistent"}, 1, "--out is required"},
                      Case{kOffline, Offline({"--bogus"}), 1, "--bogus"},
                      Case{kRadarOffline, {"--dataset", "d", "--out", "f", "--threads", "2x"}, 1, "--threads"},
                      Case{kRadarEval, {"--dataset", "d"}, 1, "--radar-log is required"}));

INSTANTIATE_TEST_SUITE_P(
    Eval, ToolBadOption,
    ::testing::Values(Case{kEval, {"--truth", "a", "--est", "b", "--delta", "-1"}, 1, "--delta"},
                      Case{kEval, {"--truth", "a", "--est", "b", "--max-dt", "inf"}, 1, "finite"},
                      Case{kEval, {"--truth", "a", "--est", "b", "--truth-vel", "c"}, 1, "--est-vel"}));

INSTANTIATE_TEST_SUITE_P(
    Sim, ToolBadOption,
    ::testing::Values(Case{kSim, {"--scenario", "s", "--vehicle", "v", "--seed", "-1", "--stats-only"}, 2, "--seed"},
                      Case{kSim, {"--scenario", "s", "--vehicle", "v", "--seed", "1.5", "--stats-only"}, 2, "--seed"},
                      Case{kSim, {"--scenario", "s", "--vehicle", "v", "--out", "o", "--stats-only"}, 2, "excludes"},
                      Case{kSim, {"--scenario", "s", "--vehicle", "v"}, 2, "--out DIR or --stats-only"}));

INSTANTIATE_TEST_SUITE_P(
    BeamRender, ToolBadOption,
    ::testing::Values(Case{kBeamRender, {"--dataset", "d", "--index", "-3", "--out", "x.png"}, 2, "--index"},
                      Case{kBeamRender, {"--dataset", "d", "--index", "1", "--out", "x.png", "--scale", "9"}, 2, "--scale"},
                      Case{kBeamRender, {"--index", "1", "--out", "x.png"}, 2, "--beam-file or --dataset"}));

INSTANTIATE_TEST_SUITE_P(
    TopicRecordMcap, ToolBadOption,
    ::testing::Values(Case{kTopic, {}, 1, "subcommand"},
                      Case{kTopic, {"echo", "roamer/state", "--timeout", "abc"}, 1, "--timeout"},
                      Case{kTopic, {"list", "--domain", "999"}, 1, "--domain"},
                      Case{kRecord, {"--out", "x.mcap", "--duration", "0"}, 2, "--duration"},
                      Case{kRecord, {"--out", "x.mcap", "--domain", "233"}, 2, "--domain"},
                      Case{kRecord, {"--out", "x.mcap", "--domain", "0x10"}, 2, "whole decimal number"},
                      Case{kRecord, {"--out", "x.mcap", "--topics", "roamer/nope"}, 2, "unknown topic 'roamer/nope'"},
                      Case{kMcap, {"replay", "f.mcap", "--rate", "-1"}, 2, "--rate"},
                      Case{kMcap, {"info"}, 2, "file is required"},
                      Case{kMcap, {"info", "f.mcap", "--rate", "2"}, 2, "--rate"}));

INSTANTIATE_TEST_SUITE_P(
    Listeners, ToolBadOption,
    ::testing::Values(Case{kStateLogger, {"--prefix", "p", "--seconds", "abc"}, 1, "--seconds"},
                      Case{kStateLogger, {"--prefix", "p", "--domain", "x"}, 1, "--domain"},
                      Case{kListener, {"--seconds", "-1"}, 1, "--seconds"}));

}  // namespace

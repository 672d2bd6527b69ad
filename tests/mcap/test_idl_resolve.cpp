#include <gtest/gtest.h>

#include <map>

#include "roamer/mcap/idl_resolve.h"

using namespace roamer::mcap;

namespace {

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

IdlLoader MapLoader(std::map<std::string, std::string> files) {
  return [files](const std::string& name) -> std::optional<std::string> {
    auto it = files.find(name);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
}

}  // namespace

TEST(IdlResolve, ProjectIdlFilesFlattenWithTheHeaderOnce) {
  const auto load = DirectoryIdlLoader(std::string(ROAMER_SOURCE_DIR) + "/idl");
  for (const char* f :
       {"Imu.idl", "RadarVelocity.idl", "LidarOdometry.idl", "State.idl", "Health.idl"}) {
    auto text = ResolveIdlIncludes(f, load);
    ASSERT_TRUE(text) << text.reason;
    EXPECT_EQ(Count(*text, "#include"), 0u) << f;
    EXPECT_EQ(Count(*text, "struct MessageHeader"), 1u) << f;
    // The header comes before its first use.
    EXPECT_LT(text->find("struct MessageHeader"), text->find("MessageHeader header;")) << f;
  }
}

TEST(IdlResolve, DiamondIncludesOnceAndCyclesAndMissingFilesAreErrors) {
  auto ok =
      ResolveIdlIncludes("a.idl", MapLoader({{"a.idl", "#include \"b.idl\"\n#include <c.idl>\nA\n"},
                                             {"b.idl", "  #include \"c.idl\"\nB\n"},
                                             {"c.idl", "C\n"}}));
  ASSERT_TRUE(ok) << ok.reason;
  EXPECT_EQ(*ok, "C\nB\nA\n");

  auto cycle = ResolveIdlIncludes(
      "a.idl", MapLoader({{"a.idl", "#include \"b.idl\"\n"}, {"b.idl", "#include \"a.idl\"\n"}}));
  ASSERT_FALSE(cycle);
  EXPECT_NE(cycle.reason.find("cycle"), std::string::npos) << cycle.reason;

  auto missing = ResolveIdlIncludes("a.idl", MapLoader({{"a.idl", "#include \"x.idl\"\n"}}));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.reason.find("x.idl"), std::string::npos);
  EXPECT_NE(missing.reason.find("a.idl"), std::string::npos);

  EXPECT_FALSE(ResolveIdlIncludes("a.idl", MapLoader({{"a.idl", "#include\n"}})));
  EXPECT_FALSE(ResolveIdlIncludes("nope.idl", MapLoader({})));
}

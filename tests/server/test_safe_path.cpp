// Request paths never leave their root: "..", absolute paths, %-encoded tricks and symlinks out are refused.
#include <gtest/gtest.h>

#include <fstream>

#include "server/http/safe_path.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::http {
namespace {

TEST(DecodePathSegments, DecodesAndSplits) {
  const auto segments = decode_path_segments("/api/models/david%5Farm/meshes/a%20b.glb?x=1");
  ASSERT_TRUE(segments);
  EXPECT_EQ(*segments, (std::vector<std::string>{"api", "models", "david_arm", "meshes", "a b.glb"}));
  EXPECT_EQ(*decode_path_segments("/"), (std::vector<std::string>{""}));
  EXPECT_EQ(*decode_path_segments("/dir/"), (std::vector<std::string>{"dir", ""}));
}

TEST(DecodePathSegments, RefusesEveryWayOut) {
  for (const char* target : {"/a/../b", "/..", "/a/./b", "/a/%2e%2e/b", "/a/%2E%2E", "/a/..%2fb", "/a/%2fetc%2fpasswd",
                             "/a/%5c..%5cb", "/a/%00", "/a/%zz", "/a/%2", "relative", ""})
    EXPECT_FALSE(decode_path_segments(target)) << target;
}

TEST(ResolveWithin, FollowsSymlinksOnlyWhenTheyStayInside) {
  const std::filesystem::path dir = test::scratch_dir("safe_path");
  const std::filesystem::path root = dir / "root", outside = dir / "outside";
  std::filesystem::create_directories(root / "sub");
  std::filesystem::create_directories(outside);
  std::ofstream(root / "sub" / "inside.txt") << "in";
  std::ofstream(outside / "secret.txt") << "out";
  std::filesystem::create_symlink(outside / "secret.txt", root / "link_out.txt");
  std::filesystem::create_symlink(root / "sub" / "inside.txt", root / "link_in.txt");
  std::filesystem::create_directory_symlink(outside, root / "dir_out");

  const auto inside = resolve_within(root, {"sub", "inside.txt"});
  ASSERT_TRUE(inside);
  EXPECT_EQ(*inside, std::filesystem::canonical(root / "sub" / "inside.txt"));
  EXPECT_TRUE(resolve_within(root, {"link_in.txt"}));
  EXPECT_FALSE(resolve_within(root, {"link_out.txt"}));
  EXPECT_FALSE(resolve_within(root, {"dir_out", "secret.txt"}));
  EXPECT_FALSE(resolve_within(root, {"missing.txt"}));
}

TEST(PercentEncodeSegment, RoundTripsThroughDecode) {
  const std::string name = "a b/c%d..e_~";
  const auto segments = decode_path_segments(std::string("/").append(percent_encode_segment(name)));
  // The encoded '/' decodes to '/', which a segment may not hold: refused rather than split.
  EXPECT_FALSE(segments);
  const std::string safe = "mesh name (1).v2";
  EXPECT_EQ(*decode_path_segments(std::string("/").append(percent_encode_segment(safe))), (std::vector<std::string>{safe}));
}

TEST(OriginForm, AnAbsoluteTargetBecomesItsPathAndQuery) {
  EXPECT_EQ(origin_form("http://127.0.0.1:8080/api/jobs?limit=2"), "/api/jobs?limit=2");
  EXPECT_EQ(origin_form("HTTPS://host/"), "/");
  EXPECT_EQ(origin_form("http://host"), "/");
  EXPECT_EQ(origin_form("http://host?x=1"), "/?x=1");
  EXPECT_EQ(origin_form("/api/models"), "/api/models");                // origin form already
  EXPECT_EQ(origin_form("/a?next=http://b/c"), "/a?next=http://b/c");  // a URL inside the query stays
  EXPECT_EQ(origin_form("ftp://host/x"), "ftp://host/x");              // not HTTP: left to be refused as no path
}

TEST(PercentDecode, DecodesEscapesAndRefusesMalformedOnes) {
  EXPECT_EQ(*percent_decode("%32%30"), "20");
  EXPECT_EQ(*percent_decode("a%2Fb"), "a/b");
  EXPECT_EQ(*percent_decode(""), "");
  EXPECT_FALSE(percent_decode("%2"));
  EXPECT_FALSE(percent_decode("%zz"));
  EXPECT_FALSE(percent_decode("5%"));
}

}  // namespace
}  // namespace nnm::http

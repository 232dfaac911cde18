// What `wadc launch --host` says of a plain run on a host's network (cli/launch.hpp).
#include <gtest/gtest.h>

#include "cli/launch.hpp"

namespace wadc::cli {
namespace {

TEST(PlainAcrossHostsWarning, OnlyPlainAndBeyondLoopback) {
  const LaunchHost lan{"areas", "192.0.2.2", {"area-1"}};
  const std::string warning = PlainAcrossHostsWarning(lan, false);
  EXPECT_NE(warning.find("192.0.2.2"), std::string::npos) << warning;
  EXPECT_NE(warning.find("anyone on that network can join"), std::string::npos) << warning;
  EXPECT_EQ(PlainAcrossHostsWarning(lan, true), "");
  EXPECT_EQ(PlainAcrossHostsWarning({"grid", "127.0.0.1", {}}, false), "");
  EXPECT_EQ(PlainAcrossHostsWarning({"grid", "127.3.2.1", {}}, false), "");  // all of 127/8
  EXPECT_NE(PlainAcrossHostsWarning({"grid", "128.0.0.1", {}}, false), "");
}

}  // namespace
}  // namespace wadc::cli

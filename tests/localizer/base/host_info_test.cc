#include "localizer/base/host_info.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace vl {
namespace {

TEST(HostInfo, NamesTheHostAndItsProcessor) {
  EXPECT_FALSE(HostName().empty());
  const std::string model = CpuModel();
  ASSERT_FALSE(model.empty());
  std::stringstream cpuinfo;
  cpuinfo << std::ifstream("/proc/cpuinfo").rdbuf();
  if (cpuinfo.str().find("model name") == std::string::npos) {
    EXPECT_EQ(model, "unknown");
  } else {
    EXPECT_NE(cpuinfo.str().find(": " + model + "\n"), std::string::npos)
        << model;
  }
}

}  // namespace
}  // namespace vl

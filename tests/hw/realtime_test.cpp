// The process settings fail soft with a warning that says what was not applied.
#include "hw/realtime.hpp"

#include <gtest/gtest.h>

namespace stride::hw {
namespace {

TEST(Realtime, UnavailableSettingsWarnAndNameThemselves) {
  RealtimeOptions o;
  o.cpu = 1023;  // no such CPU here
  const auto w = apply_realtime(o);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("CPU pinning to 1023 not applied"), std::string::npos) << w[0];
  EXPECT_TRUE(apply_realtime(RealtimeOptions{}).empty()) << "nothing asked, nothing to warn";
}

}  // namespace
}  // namespace stride::hw

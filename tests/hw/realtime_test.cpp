// Real-time pacing: absolute deadlines, overrun counting and re-basing; the process settings fail
// soft with a warning that says what was not applied.
#include "hw/realtime.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace stride::hw {
namespace {

TEST(RtPacer, SleepsToDeadlinesAndCountsAnOverrunOnce) {
  RtPacer p(0.002);
  p.start();
  for (int k = 0; k < 10; ++k) p.wait();
  const double t10 = p.elapsed_s();
  EXPECT_GE(t10, 0.020 - 1e-4) << "never early";
  const long before = p.overruns();
  std::this_thread::sleep_for(std::chrono::milliseconds(15));  // a stalled cycle
  p.wait();
  EXPECT_EQ(p.overruns(), before + 1) << "one overrun, no burst of late cycles";
  const double t_after = p.elapsed_s();
  p.wait();
  EXPECT_GE(p.elapsed_s() - t_after, 0.0015) << "the schedule restarted from the late cycle";
  EXPECT_EQ(p.cycles(), 12);
}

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

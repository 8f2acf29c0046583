// The CLI's progress line (apps/stickslip/commands.hpp, Progress): the percentage, and for work in
// chunks (basin, map) the time left extrapolated from the rate since the first update.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>

#include "commands.hpp"

namespace {

using stickslip::cli::duration_text;
using stickslip::cli::Progress;

// What a Progress writes to std::cerr while `body` runs.
template <class F>
std::string stderr_of(F body) {
  std::ostringstream captured;
  std::streambuf* old = std::cerr.rdbuf(captured.rdbuf());
  body();
  std::cerr.rdbuf(old);
  return captured.str();
}

TEST(ProgressLine, DurationsReadInSecondsMinutesAndHours) {
  EXPECT_EQ(duration_text(0.4), "0 s");
  EXPECT_EQ(duration_text(12.4), "12 s");
  EXPECT_EQ(duration_text(59.6), "1 min 0 s");  // rounded to the second first
  EXPECT_EQ(duration_text(190), "3 min 10 s");
  EXPECT_EQ(duration_text(3599.6), "1 h 0 min");
  EXPECT_EQ(duration_text(7530), "2 h 6 min");  // 125.5 min, to the nearest minute
  EXPECT_EQ(duration_text(-3), "0 s");
}

TEST(ProgressLine, TheTimeLeftIsTheRateSinceTheFirstUpdateExtrapolated) {
  const std::string text = stderr_of([] {
    Progress p("basin", false, true);
    p.update(0.4);  // a resumed run: 40% restored from the checkpoint at once
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    p.update(0.7);  // 30% in ~1.1 s: the other 30% takes as long again
    p.done();
  });
  EXPECT_EQ(text.rfind("\rbasin: 40%", 0), 0u) << text;
  const std::regex left(R"(\rbasin: 70%, about ([0-9]+) s left)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, left)) << text;
  // elapsed (1.1 s and what the machine adds) * 0.3 / 0.3: the restored 40% is not speed (that
  // would give 0.47 s, "0 s").
  EXPECT_GE(std::stoi(m[1]), 1) << text;
  EXPECT_LE(std::stoi(m[1]), 5) << text;
  // The last line blanks what the longer one before it left on the terminal.
  const std::size_t done = text.rfind("\rbasin: done");
  ASSERT_NE(done, std::string::npos) << text;
  EXPECT_EQ(text.size() - done, std::string("\rbasin: 70%, about 1 s left").size() + 1) << text;
}

TEST(ProgressLine, WithoutAnEstimateOrWhenQuietTheLineSaysOnlyThePercentageOrNothing) {
  const std::string plain = stderr_of([] {
    Progress p("cycles", false);
    p.update(0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    p.update(0.5);
    p.update(0.501);  // the same percentage: no new line
    p.done();
  });
  EXPECT_EQ(plain, "\rcycles: 0%\rcycles: 50%\rcycles: done\n");
  const std::string quiet = stderr_of([] {
    Progress p("basin", true, true);
    p.update(0.5);
    p.done();
  });
  EXPECT_EQ(quiet, "");
}

}  // namespace

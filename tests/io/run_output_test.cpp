#include "io/run_output.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace ballast::io {
namespace {

TEST(StageSecondsLeft, FreshStageExtrapolatesItsRate) {
  // A quarter done in 100 s: three quarters more take 300 s.
  EXPECT_DOUBLE_EQ(stage_seconds_left(100.0, 0.0, 0.25), 300.0);
}

TEST(StageSecondsLeft, ResumedStageCountsOnlyWhatThisProcessDid) {
  // Resumed at 40 %, now at 50 % after 60 s: 10 % a minute, so 50 % more takes 300 s. Counting the
  // 40 % done before the restart as this process's work would give 60 s.
  EXPECT_DOUBLE_EQ(stage_seconds_left(60.0, 0.4, 0.5), 300.0);
}

TEST(StageSecondsLeft, UnknownUntilSomeProgressIsMade) {
  EXPECT_LT(stage_seconds_left(0.0, 0.0, 0.0), 0.0);
  EXPECT_LT(stage_seconds_left(10.0, 0.3, 0.3), 0.0);
  EXPECT_LT(stage_seconds_left(10.0, 0.0, -1.0), 0.0);
}

// A run killed before its first break never closes its log: the header must be on disk already.
TEST(BreakLogWriter, TheHeaderIsOnDiskBeforeTheFirstBreak) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("ballast_breaks_" + std::to_string(::getpid()) + ".csv");
  {
    const BreakLogWriter log(file);
    std::ifstream in(file);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("time,step,x,y,z,mode,", 0), 0u) << header;
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace ballast::io

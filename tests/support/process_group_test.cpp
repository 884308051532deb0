// ProcessGroup judges how the processes it stops end: exit code 0, or the
// running test fails naming the process (no DDS: shell children).
#include "process_group.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

namespace mhm::testing {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// A shell that ends with `code` on SIGTERM (its sleep is in the background,
// so the trap runs at once).
std::vector<std::string> ends_with_on_sigterm(int code) {
  return {"-c", "trap 'exit " + std::to_string(code) + "' TERM; sleep 60 & wait"};
}

// The messages of the failures `stop` records, instead of failing this test.
template <class Stop>
std::vector<std::string> failures_of(Stop stop) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    stop();
  }
  std::vector<std::string> out;
  for (int i = 0; i < results.size(); ++i) out.emplace_back(results.GetTestPartResult(i).message());
  return out;
}

std::string scratch() {
  const auto dir = std::filesystem::temp_directory_path() / ("mhm_process_group_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(ProcessGroup, AProcessThatEndsWithExitCodeZeroWhenStoppedPasses) {
  ProcessGroup group(scratch());
  group.start("clean", "/bin/sh", ends_with_on_sigterm(0));
  std::this_thread::sleep_for(200ms);  // its trap is set
  const auto results = failures_of([&] { group.stop_all(); });
  EXPECT_TRUE(results.empty()) << results.front();
}

TEST(ProcessGroup, AProcessThatEndsOtherwiseWhenStoppedFailsTheTestNamingIt) {
  ProcessGroup group(scratch());
  group.start("player_3", "/bin/sh", ends_with_on_sigterm(3));
  std::this_thread::sleep_for(200ms);
  const auto results = failures_of([&] { group.stop_all(); });
  ASSERT_EQ(results.size(), 1u);
  EXPECT_THAT(results[0], HasSubstr("player_3"));
  EXPECT_THAT(results[0], HasSubstr("exit code 3"));
}

TEST(ProcessGroup, AProcessStillRunningAfterTheGraceFailsTheTest) {
  ProcessGroup group(scratch());
  group.start("stubborn", "/bin/sh", {"-c", "trap '' TERM; sleep 60 & wait; sleep 60"});
  std::this_thread::sleep_for(200ms);
  const auto results = failures_of([&] { group.stop_all(500ms); });
  ASSERT_EQ(results.size(), 1u);
  EXPECT_THAT(results[0], HasSubstr("stubborn"));
  EXPECT_THAT(results[0], HasSubstr("did not end within 500 ms"));
}

TEST(ProcessGroup, AProcessStoppedOneByOneIsJudgedToo) {
  ProcessGroup group(scratch());
  group.start("manager", "/bin/sh", ends_with_on_sigterm(4));
  std::this_thread::sleep_for(200ms);
  const auto results = failures_of([&] {
    group.signal("manager", SIGTERM);
    EXPECT_TRUE(group.wait_exit("manager", 5s).has_value());
  });
  ASSERT_EQ(results.size(), 1u);
  EXPECT_THAT(results[0], HasSubstr("manager"));
}

TEST(ProcessGroup, AProcessTheTestKilledOrThatEndedBeforeTheStopIsTheTestsToJudge) {
  ProcessGroup group(scratch());
  group.start("killed", "/bin/sh", ends_with_on_sigterm(0));
  group.start("refused", "/bin/sh", {"-c", "exit 2"});
  std::this_thread::sleep_for(200ms);
  group.signal("killed", SIGKILL);
  EXPECT_TRUE(group.wait_exit("refused", 5s).has_value());
  const auto results = failures_of([&] { group.stop_all(); });
  EXPECT_TRUE(results.empty()) << results.front();
}

}  // namespace
}  // namespace mhm::testing

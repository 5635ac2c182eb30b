#include "vantage/telemetry/telemetry_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "config_block.hpp"

namespace vantage::telemetry {
namespace {

TelemetryConfig read_config(const std::string& yaml) {
  return vantage::testing::read_block<TelemetryConfig>(yaml, "telemetry");
}

TEST(TelemetryConfig, DefaultsStandWhenKeysAreAbsent) {
  const TelemetryConfig c = read_config("telemetry: {}\n");
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.domain_id, 0);
  EXPECT_EQ(c.camera_pose_rate_hz, 30.0);
  EXPECT_EQ(c.map_stats_rate_hz, 5.0);
  EXPECT_EQ(c.view_selection_rate_hz, 5.0);
  EXPECT_EQ(c.timing_rate_hz, 1.0);
  EXPECT_EQ(c.object_stats_rate_hz, 5.0);
  EXPECT_TRUE(c.wake_on_report);
  EXPECT_EQ(c.drain_period_s, 0.0005);
  EXPECT_EQ(c.cpu, -1);
}

TEST(TelemetryConfig, ReadsEveryKey) {
  const TelemetryConfig c = read_config(
      "telemetry:\n"
      "  enabled: false\n"
      "  domain_id: 17\n"
      "  camera_pose_rate_hz: 100\n"
      "  map_stats_rate_hz: 2.5\n"
      "  view_selection_rate_hz: 1\n"
      "  timing_rate_hz: 0.5\n"
      "  object_stats_rate_hz: 20\n"
      "  wake_on_report: false\n"
      "  drain_period_s: 0.002\n"
      "  cpu: 0\n");
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.domain_id, 17);
  EXPECT_EQ(c.camera_pose_rate_hz, 100.0);
  EXPECT_EQ(c.map_stats_rate_hz, 2.5);
  EXPECT_EQ(c.view_selection_rate_hz, 1.0);
  EXPECT_EQ(c.timing_rate_hz, 0.5);
  EXPECT_EQ(c.object_stats_rate_hz, 20.0);
  EXPECT_FALSE(c.wake_on_report);
  EXPECT_EQ(c.drain_period_s, 0.002);
  EXPECT_EQ(c.cpu, 0);
}

void expect_error(const std::string& yaml, const std::string& key) {
  vantage::testing::expect_block_error<TelemetryConfig>(yaml, "telemetry", key);
}

TEST(TelemetryConfig, RejectsUnknownKeysAndOutOfRangeValues) {
  expect_error("telemetry:\n  camera_rate_hz: 10\n", "telemetry.camera_rate_hz");
  expect_error("telemetry:\n  domain_id: 233\n", "telemetry.domain_id");
  expect_error("telemetry:\n  domain_id: -1\n", "telemetry.domain_id");
  expect_error("telemetry:\n  camera_pose_rate_hz: 0\n", "telemetry.camera_pose_rate_hz");
  expect_error("telemetry:\n  map_stats_rate_hz: -5\n", "telemetry.map_stats_rate_hz");
  expect_error("telemetry:\n  timing_rate_hz: .nan\n", "telemetry.timing_rate_hz");
  expect_error("telemetry:\n  view_selection_rate_hz: fast\n", "telemetry.view_selection_rate_hz");
  expect_error("telemetry:\n  object_stats_rate_hz: 1e5\n", "telemetry.object_stats_rate_hz");
  expect_error("telemetry:\n  drain_period_s: 1\n", "telemetry.drain_period_s");
  expect_error("telemetry:\n  enabled: maybe\n", "telemetry.enabled");
  expect_error("telemetry:\n  wake_on_report: sometimes\n", "telemetry.wake_on_report");
  expect_error("telemetry:\n  cpu: -2\n", "telemetry.cpu");
  expect_error("telemetry:\n  cpu: 4096\n", "telemetry.cpu");
  expect_error("telemetry:\n  cpu: 0.5\n", "telemetry.cpu");
}

}  // namespace
}  // namespace vantage::telemetry

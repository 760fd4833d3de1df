#include "counterswarm/io/metrics_csv.h"

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"
#include "support/temp_dir.h"

namespace counterswarm::io {
namespace {

TEST(MetricsCsv, WriteReadAndAppend) {
  testing::TempDir dir;
  const auto path = dir.path() / "metrics.csv";
  {
    MetricsCsv csv(path, {"step", "reward"});
    csv.Write({100, -1.5});
    EXPECT_THROW(csv.Write({1}), Error);
  }
  {
    MetricsCsv csv(path, {"step", "reward"}, /*append=*/true);
    csv.Write({200, 2.25});
  }
  const MetricsTable t = ReadMetricsCsv(path);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(t.rows[1][t.Column("reward")], 2.25);
  EXPECT_THROW(t.Column("nope"), Error);
  {
    MetricsCsv csv(path, {"other"}, /*append=*/true);  // header differs: restart
  }
  EXPECT_TRUE(ReadMetricsCsv(path).rows.empty());
}

}  // namespace
}  // namespace counterswarm::io

namespace counterswarm::io {
namespace {

TEST(MetricsRow, FilledByNameAndRefusedWhenIncomplete) {
  MetricsRow row({"env_steps", "reward", "wall_s"});
  row.Set("wall_s", 2.5);
  row.Set("env_steps", 4096);
  try {
    row.values();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'reward' was never set"), std::string::npos);
  }
  row.Set("reward", -3);
  EXPECT_EQ(row.values(), (std::vector<double>{4096, -3, 2.5}));
  EXPECT_THROW(row.Set("rewrad", 1), Error);
  row.Clear();
  EXPECT_THROW(row.values(), Error);
  EXPECT_EQ(FormatMetricsLine({4096, -3, 2.5}), "4096,-3,2.5");
}

TEST(MetricsCsv, KeepRowsBelowDropsLaterRowsAndKeepsLinesExactly) {
  testing::TempDir dir;
  const auto path = dir.path() / "metrics.csv";
  {
    MetricsCsv csv(path, {"env_steps", "reward"});
    MetricsRow row(csv.columns());
    for (int k = 1; k <= 4; ++k) {
      row.Set("env_steps", 100 * k);
      row.Set("reward", 0.123456789 * k);
      csv.Write(row);
    }
    MetricsRow other({"reward", "env_steps"});
    other.Set("reward", 1);
    other.Set("env_steps", 1);
    EXPECT_THROW(csv.Write(other), Error);  // same names, other order
  }
  KeepRowsBelow(path, "env_steps", 300);
  EXPECT_EQ(ReadFile(path), "env_steps,reward\n100,0.123457\n200,0.246914\n");
  {
    MetricsCsv csv(path, {"env_steps", "reward"}, /*append=*/true);
    csv.WriteLine("300,9");
  }
  EXPECT_EQ(ReadMetricsCsv(path).rows.size(), 3u);
  EXPECT_THROW(KeepRowsBelow(path, "steps", 1), Error);
}

}  // namespace
}  // namespace counterswarm::io

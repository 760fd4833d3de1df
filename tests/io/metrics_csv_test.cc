#include "counterswarm/io/metrics_csv.h"

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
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

// metrics.csv of a run directory: a header row of column names, then one row per logging
// interval. Each row is appended and flushed, so a crashed run keeps its curve.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace counterswarm::io {

class MetricsCsv {
 public:
  /// Opens `path`. With `append` and an existing file whose header equals `columns`, rows
  /// are appended (used by --resume); otherwise the file is (re)started with the header.
  MetricsCsv(const std::filesystem::path& path, std::vector<std::string> columns,
             bool append = false);
  /// Appends one row; `values.size()` must equal the column count.
  void Write(const std::vector<double>& values);
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::vector<std::string> columns_;
  std::ofstream out_;
  std::filesystem::path path_;
};

/// Reads a metrics CSV back: column names and rows of numbers. Throws on ragged rows.
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of a column; throws Error naming the column when absent.
  size_t Column(const std::string& name) const;
};
MetricsTable ReadMetricsCsv(const std::filesystem::path& path);

}  // namespace counterswarm::io

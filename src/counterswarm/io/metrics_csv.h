// metrics.csv of a run directory: a header row of column names, then one row per logging
// interval. Each row is appended and flushed, so a crashed run keeps its curve.
#pragma once

#include <filesystem>
#include <fstream>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace counterswarm::io {

/// One metrics row filled by column name: every column must be set before it is written,
/// so a row cannot silently shift when columns are added or reordered.
class MetricsRow {
 public:
  explicit MetricsRow(std::vector<std::string> columns);
  /// Sets `column`; throws Error naming it when the row has no such column.
  void Set(std::string_view column, double value);
  /// The values in column order; throws Error naming the first column never set.
  const std::vector<double>& values() const;
  const std::vector<std::string>& columns() const { return columns_; }
  /// Marks every column unset again.
  void Clear();

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
  std::vector<uint8_t> set_;
};

/// A row formatted as metrics.csv writes it (integers without a fraction, else 6 digits).
std::string FormatMetricsLine(const std::vector<double>& values);

class MetricsCsv {
 public:
  /// Opens `path`. With `append` and an existing file whose header equals `columns`, rows
  /// are appended (used by --resume); otherwise the file is (re)started with the header.
  MetricsCsv(const std::filesystem::path& path, std::vector<std::string> columns,
             bool append = false);
  /// Appends one row; `values.size()` must equal the column count.
  void Write(const std::vector<double>& values);
  /// Appends a row filled by name (its columns must be this file's, in order).
  void Write(const MetricsRow& row);
  /// Appends an already formatted line (FormatMetricsLine), e.g. one kept in a checkpoint.
  void WriteLine(const std::string& line);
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

/// Rewrites `path` atomically keeping the header and the rows whose `column` value is below
/// `limit` (the lines byte for byte), e.g. before a resumed run appends the row of its
/// checkpoint. Throws Error when the file or the column is missing.
void KeepRowsBelow(const std::filesystem::path& path, const std::string& column, double limit);

}  // namespace counterswarm::io

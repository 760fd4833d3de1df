#include "counterswarm/io/metrics_csv.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"

namespace counterswarm::io {

namespace {
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
std::string JoinCsv(const std::vector<std::string>& cells) {
  std::string s;
  for (size_t i = 0; i < cells.size(); ++i) s += (i ? "," : "") + cells[i];
  return s;
}
}  // namespace

MetricsCsv::MetricsCsv(const std::filesystem::path& path, std::vector<std::string> columns,
                       bool append)
    : columns_(std::move(columns)), path_(path) {
  for (const auto& c : columns_) {
    ThrowUnless(!c.empty() && c.find(',') == std::string::npos,
                "metrics column name '{}' must be non-empty and contain no comma", c);
  }
  bool keep = false;
  if (append && std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::string header;
    std::getline(in, header);
    keep = header == JoinCsv(columns_);
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  out_.open(path, keep ? std::ios::app : std::ios::trunc);
  ThrowUnless(out_.good(), "cannot open metrics file '{}' for writing", path.string());
  if (!keep) out_ << JoinCsv(columns_) << "\n" << std::flush;
}

MetricsRow::MetricsRow(std::vector<std::string> columns)
    : columns_(std::move(columns)), values_(columns_.size(), 0.0), set_(columns_.size(), 0) {}

void MetricsRow::Set(std::string_view column, double value) {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == column) {
      values_[i] = value;
      set_[i] = 1;
      return;
    }
  }
  throw Error(fmt::format("metrics row has no column '{}' (columns: {})", column,
                          JoinCsv(columns_)));
}

const std::vector<double>& MetricsRow::values() const {
  for (size_t i = 0; i < columns_.size(); ++i)
    ThrowUnless(set_[i] != 0, "metrics column '{}' was never set for this row", columns_[i]);
  return values_;
}

void MetricsRow::Clear() { std::fill(set_.begin(), set_.end(), 0); }

void MetricsCsv::Write(const MetricsRow& row) {
  ThrowUnless(row.columns() == columns_, "metrics row columns ({}) differ from the file's ({})",
              JoinCsv(row.columns()), JoinCsv(columns_));
  Write(row.values());
}

void MetricsCsv::WriteLine(const std::string& line) { out_ << line << "\n" << std::flush; }

void MetricsCsv::Write(const std::vector<double>& values) {
  ThrowUnless(values.size() == columns_.size(), "metrics row has {} values, expected {} ({})",
              values.size(), columns_.size(), JoinCsv(columns_));
  out_ << FormatMetricsLine(values) << "\n" << std::flush;
}

std::string FormatMetricsLine(const std::vector<double>& values) {
  std::string line;
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    const double v = values[i];
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
      line += fmt::format("{}", static_cast<int64_t>(v));
    } else {
      line += fmt::format("{:.6g}", v);
    }
  }
  return line;
}

size_t MetricsTable::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw Error(fmt::format("metrics have no column '{}'", name));
}

MetricsTable ReadMetricsCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  ThrowUnless(in.good(), "cannot open metrics file '{}'", path.string());
  MetricsTable table;
  std::string line;
  ThrowUnless(static_cast<bool>(std::getline(in, line)), "metrics file '{}' is empty",
              path.string());
  table.columns = SplitCsv(line);
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto cells = SplitCsv(line);
    ThrowUnless(cells.size() == table.columns.size(), "{}:{}: row has {} cells, expected {}",
                path.string(), line_no, cells.size(), table.columns.size());
    std::vector<double> row;
    for (const auto& c : cells) {
      try {
        row.push_back(std::stod(c));
      } catch (const std::exception&) {
        throw Error(fmt::format("{}:{}: '{}' is not a number", path.string(), line_no, c));
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

void KeepRowsBelow(const std::filesystem::path& path, const std::string& column, double limit) {
  const MetricsTable table = ReadMetricsCsv(path);
  const size_t c = table.Column(column);
  std::ifstream in(path);
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (table.rows[row++][c] < limit) out += line + "\n";
  }
  AtomicWriteFile(path, out);
}

}  // namespace counterswarm::io

#pragma once
// Where the report's sections put their output: the Markdown text, CSV tables and figures in
// the report directory (internal to io/report).

#include "io/report/raster_plot.hpp"
#include "io/report/report.hpp"

#include <string>
#include <vector>

namespace ballast::io::report {

/// Collects report.md and writes the files of each section into the report directory.
class ReportSink {
 public:
  ReportSink(std::filesystem::path dir, ReportSummary& summary) : dir_(std::move(dir)), summary_(summary) {}
  /// Appends Markdown text (a line break is added).
  void line(const std::string& text = {}) { md_ += text + "\n"; }
  /// Appends a Markdown table.
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  /// Writes NAME.csv and links it in the Markdown.
  void csv(const std::string& name, const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  /// Renders and writes NAME.png and shows it in the Markdown.
  void figure(const std::string& name, const Plot& plot);
  /// Records a file written by someone else (VTK) and links it.
  void file(const std::string& name, const std::string& what);
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] ReportSummary& summary() { return summary_; }
  /// Writes report.md.
  void finish();

 private:
  std::filesystem::path dir_;
  ReportSummary& summary_;
  std::string md_;
};

/// "%.Ng" of a value.
std::string fmt(double v, int digits = 4);
/// A fixed number of decimals.
std::string fixed(double v, int decimals);

/// Sections 1-4 and 6 (time series and break log) and 5, 7, 8 (snapshots).
void timeseries_sections(const RunContext& run, ReportSink& out);
void snapshot_sections(const RunContext& run, ReportSink& out);

}  // namespace ballast::io::report

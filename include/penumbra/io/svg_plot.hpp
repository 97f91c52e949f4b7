#pragma once
// Small log-log line plots as SVG, for the figures `penumbra bench` writes into docs/.

#include <string>
#include <vector>

namespace penumbra {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y; ///< positive values (log axes); non-positive points are skipped
  bool line = true;         ///< join the points; otherwise markers only
};

struct LogLogPlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  /// The plot as a standalone SVG document (640×440), axes at whole decades.
  std::string to_svg() const;
};

/// Write text to a file; throws std::runtime_error naming the file if it cannot.
void write_text_file(const std::string& path, const std::string& text);

} // namespace penumbra

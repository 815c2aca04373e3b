#pragma once
/// \file
/// Plots as PNG or SVG, drawn by gnuplot (Debian's gnuplot-nox): vigil writes a gnuplot script
/// with the data inline and runs it. One Figure holds one or more panels stacked vertically.
/// The output format follows the file extension (.png or .svg). Writing is atomic.

#include <deque>
#include <string>
#include <vector>

namespace vigil::plot {

enum class Style {
  kLines,        ///< polyline through (x, y)
  kPoints,       ///< markers at (x, y)
  kLinesPoints,  ///< both
  kSteps,        ///< piecewise constant (slack after a reset, fuel levels)
  kErrorBars,    ///< (x, y) with symmetric error `err`, joined by lines
  kLabels,       ///< text `labels[i]` at (x, y)
  kVectors,      ///< arrows from (x, y) to (x + dx, y + dy)
};

struct Series {
  std::string title;  ///< legend entry; empty = no entry
  Style style = Style::kLines;
  std::vector<double> x, y;
  std::vector<double> err;          ///< kErrorBars
  std::vector<double> dx, dy;       ///< kVectors
  std::vector<std::string> labels;  ///< kLabels
  std::string color;                ///< gnuplot colour name or "#rrggbb"; empty = automatic
  double width = 1.5;               ///< line width
  int point_type = 7;               ///< gnuplot point type (7 = filled circle)
  double point_size = 1.0;
  bool dashed = false;
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  bool equal_axes = false;  ///< same scale on both axes (maps)
  bool log_y = false;
  std::string legend = "outside right top";  ///< gnuplot `set key` position, "off" hides it
  /// Optional fixed ranges (min == max means automatic).
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

class Figure {
 public:
  explicit Figure(std::string title = "") : title_(std::move(title)) {}
  /// Appends a panel and returns it for filling; the reference stays valid after later AddPanel.
  Panel& AddPanel(Panel panel = {});
  /// Pixel size of one panel (the image is width x panels*height).
  void SetPanelSize(int width, int height) { width_ = width, height_ = height; }

  /// Renders to `path` (.png or .svg); throws std::runtime_error naming the path and, if gnuplot
  /// is missing or fails, what to install or what gnuplot said.
  void Save(const std::string& path) const;
  /// The gnuplot script Save() would run, with `output` as the output file.
  std::string Script(const std::string& output) const;

 private:
  std::string title_;
  std::deque<Panel> panels_;  // deque: AddPanel references survive later insertions
  int width_ = 1100, height_ = 600;
};

}  // namespace vigil::plot

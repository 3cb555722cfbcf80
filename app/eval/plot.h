#pragma once
// Line and scatter plots as PNG for the evaluation: axes with ticks, labels, a title and a legend.

#include <string>
#include <vector>

#include "app/eval/image.h"

namespace blendmap::app {

struct PlotSeries {
  std::string name;
  Rgb color;
  std::vector<double> x, y;  ///< non-finite points are gaps
  bool lines = true;         ///< join consecutive points
  bool markers = true;       ///< draw a dot at each point
  double thickness = 1.5;
  std::vector<std::string> pointLabels;  ///< optional text beside each point (e.g. the swept k)
};

struct Plot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  bool logX = false;
  /// Fixed axis ranges (when lo < hi); otherwise from the data with a margin.
  double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
  /// Horizontal reference lines (value, label, colour), e.g. a target.
  struct Reference {
    double y;
    std::string label;
    Rgb color;
  };
  std::vector<Reference> references;
  int width = 760, height = 480;
};

Image renderPlot(const Plot& plot);

}  // namespace blendmap::app

// The text of result files: JSON literals, XML/HTML escapes and line plots as SVG. No sim/ code:
// vantage_controller's results use it too. Thread safety: pure functions.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vantage::controller {

// A JSON string literal (quoted, escaped); a JSON number in round-trip precision ("null" unless
// finite); text with the XML/HTML special characters escaped.
std::string json_quoted(const std::string& s);
std::string json_number(double v);
std::string xml_escaped(const std::string& s);

// A line plot of fractions in [0, 1] (y) over x >= 0: one colored polyline per curve, a legend
// with the labels, x from 0 to the largest x of any curve. With y_max > 1, y runs from 0 to
// y_max instead (counts), with the legend top right.
struct PlotCurve {
  std::string label;
  std::vector<std::pair<double, double>> points_xy;
};
std::string fraction_plot_svg(const std::vector<PlotCurve>& curves, const std::string& title,
                              const std::string& x_label, double y_max = 1.0);
}  // namespace vantage::controller

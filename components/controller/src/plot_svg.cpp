#include "vantage/controller/plot_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iterator>
#include <sstream>

namespace vantage::controller {

std::string json_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fraction_plot_svg(const std::vector<PlotCurve>& curves, const std::string& title,
                              const std::string& x_label, double y_max) {
  // Matplotlib's default cycle: distinct, readable on white.
  static constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  const double w = 640, h = 400, left = 60, right = 20, top = 40, bottom = 50;
  double max_x = 1.0;
  for (const PlotCurve& c : curves) {
    for (const auto& [x, y] : c.points_xy) max_x = std::max(max_x, x);
  }
  auto x_of = [&](double x) { return left + (w - left - right) * x / max_x; };
  y_max = std::max(y_max, 1e-9);
  auto y_of = [&](double f) { return top + (h - top - bottom) * (1.0 - f); };
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
     << "<text x=\"" << w / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
     << xml_escaped(title) << "</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double f = i / 10.0;
    os << "<line x1=\"" << left << "\" x2=\"" << w - right << "\" y1=\"" << y_of(f) << "\" y2=\""
       << y_of(f) << "\" stroke=\"#ddd\"/>\n"
       << "<text x=\"" << left - 6 << "\" y=\"" << y_of(f) + 4 << "\" text-anchor=\"end\">"
       << std::setprecision(y_max > 1.0 ? (y_max >= 20.0 ? 0 : 1) : 2) << f * y_max
       << std::setprecision(2) << "</text>\n";
  }
  for (int i = 0; i <= 5; ++i) {
    const double x = max_x * i / 5.0;
    os << "<text x=\"" << x_of(x) << "\" y=\"" << h - bottom + 18 << "\" text-anchor=\"middle\">"
       << std::setprecision(max_x >= 20.0 ? 0 : 1) << x << std::setprecision(2) << "</text>\n";
  }
  os << "<text x=\"" << (left + w - right) / 2 << "\" y=\"" << h - 12
     << "\" text-anchor=\"middle\">" << xml_escaped(x_label) << "</text>\n";
  const std::size_t n_colors = std::size(kColors);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    os << "<polyline fill=\"none\" stroke=\"" << kColors[i % n_colors]
       << "\" stroke-width=\"2\" points=\"";
    for (const auto& [x, y] : curves[i].points_xy) os << x_of(x) << ',' << y_of(y / y_max) << ' ';
    os << "\"/>\n";
  }
  // The legend, bottom right (completeness curves rise from the left, that corner stays clear);
  // top right for counts, which fall toward the end.
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const double y = y_max > 1.0
                         ? top + 16.0 + 16.0 * static_cast<double>(i)
                         : h - bottom - 14 - 16.0 * static_cast<double>(curves.size() - 1 - i);
    os << "<text x=\"" << w - right - 10 << "\" y=\"" << y << "\" text-anchor=\"end\" fill=\""
       << kColors[i % n_colors] << "\">" << xml_escaped(curves[i].label) << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace vantage::controller

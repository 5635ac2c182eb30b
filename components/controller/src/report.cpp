#include "vantage/controller/report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "report_assets.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/plot_svg.hpp"

namespace vantage::controller {

namespace {

namespace fs = std::filesystem;

// The error, one line: control characters (a parser may quote the input's) as \xNN.
[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  std::string line = file.string() + ": ";
  for (const char c : what) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      line += buf;
    } else {
      line += c;
    }
  }
  throw std::runtime_error(line);
}

// A JSON file's text (metrics.json, objects.json) as a YAML node: JSON is YAML's flow style.
YAML::Node parse_json(const std::string& text, const fs::path& file) {
  try {
    YAML::Node node = YAML::Load(text);
    if (!node.IsMap()) fail(file, "expected a JSON object");
    return node;
  } catch (const YAML::Exception& e) {
    fail(file, "line " + std::to_string(e.mark.line + 1) + ": not valid JSON: " + e.msg);
  }
}
YAML::Node read_json(const fs::path& file) {
  return parse_json(read_file(file), file);
}

// One line of a CSV file into its fields (RFC 4180 quoting).
std::vector<std::string> csv_fields(const std::string& line, const fs::path& file, int line_no) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) fail(file, "line " + std::to_string(line_no) + ": unterminated quoted field");
  return fields;
}

// A CSV file with a header line: rows of fields, each as many as the header's.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::optional<std::size_t> column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
  }
};

CsvTable read_csv(const fs::path& file) {
  std::istringstream in(read_file(file));
  CsvTable table;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> fields = csv_fields(line, file, line_no);
    if (table.header.empty()) {
      table.header = std::move(fields);
    } else if (fields.size() != table.header.size()) {
      fail(file, "line " + std::to_string(line_no) + ": expected " +
                     std::to_string(table.header.size()) + " fields, found " +
                     std::to_string(fields.size()));
    } else {
      table.rows.push_back(std::move(fields));
    }
  }
  if (table.header.empty()) fail(file, "expected a header line");
  return table;
}

// The numbers of a column, row by row; nullopt when there is no such column.
std::optional<std::vector<double>> numeric_column(const CsvTable& table, const fs::path& file,
                                                  const std::string& name) {
  const auto c = table.column(name);
  if (!c) return std::nullopt;
  std::vector<double> out;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& text = table.rows[r][*c];
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v)) {
      fail(file, "line " + std::to_string(r + 2) + ": " + name + ": expected a number, got '" +
                     text + "'");
    }
    out.push_back(v);
  }
  return out;
}

// The numbers of the named columns, row by row (a column missing: an error naming it).
std::vector<std::vector<double>> numeric_columns(const CsvTable& table, const fs::path& file,
                                                 const std::vector<std::string>& names) {
  std::vector<std::vector<double>> out;
  for (const std::string& n : names) {
    auto column = numeric_column(table, file, n);
    if (!column) fail(file, "expected a column " + n);
    out.push_back(std::move(*column));
  }
  return out;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A metrics.json value for the table: numbers with 6 significant digits, text as it is.
std::string cell_text(const YAML::Node& value) {
  if (!value || !value.IsScalar()) return "";
  const std::string& s = value.Scalar();
  if (value.Tag() == "!") return s;  // a quoted JSON string
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (!s.empty() && *end == '\0' && s.find_first_of(".eE") != std::string::npos)
    return format_number(v);
  return s;
}

// One row per scalar, keyed by its path: maps' entries as "key.entry", arrays' as "key[i]".
void metric_rows(const std::string& key, const YAML::Node& value, std::ostringstream& os) {
  if (value.IsMap()) {
    os << "<tr class=\"group\"><th colspan=\"2\">" << xml_escaped(key) << "</th></tr>\n";
    for (const auto& kv : value) metric_rows(key + "." + kv.first.Scalar(), kv.second, os);
  } else if (value.IsSequence()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      metric_rows(key + "[" + std::to_string(i) + "]", value[i], os);
  } else {
    os << "<tr data-key=\"" << xml_escaped(key) << "\"><th>" << xml_escaped(key) << "</th><td>"
       << xml_escaped(cell_text(value)) << "</td></tr>\n";
  }
}

std::string metrics_table_html(const YAML::Node& metrics) {
  std::ostringstream os;
  os << "<table id=\"metrics\" class=\"metrics\">\n";
  for (const auto& kv : metrics) metric_rows(kv.first.Scalar(), kv.second, os);
  os << "</table>\n";
  return os.str();
}

// The plots of series.csv, of the columns it has: completeness over iterations and over time,
// frontier triangles, view targets, planning success, update time, and the §7.3 score of object
// runs (vantage run's series; vantage_controller's has fewer columns).
std::string plots_html(const fs::path& file) {
  const CsvTable table = read_csv(file);
  if (table.rows.empty()) return "<p>series.csv has no rows: nothing to plot.</p>\n";
  const auto it = numeric_column(table, file, "iteration");
  if (!it) fail(file, "expected a column iteration");
  auto column = [&](const char* name) { return numeric_column(table, file, name); };
  auto time = column("virtual_time_s");
  if (!time) time = column("time_s");
  const auto surface = column("surface_coverage"), free = column("free_space_completeness"),
             frontier = column("frontier_triangles"), targets = column("view_targets"),
             success = column("planning_success_rate"), update = column("update_time_s"),
             near = column("near_changed_frontier");
  auto curve = [](const std::string& label, const std::vector<double>& x,
                  const std::vector<double>& y, double scale = 1.0) {
    PlotCurve c{label, {}};
    for (std::size_t i = 0; i < x.size(); ++i)
      if (y[i] >= 0) c.points_xy.emplace_back(x[i], scale * y[i]);
    return c;
  };
  auto max_of = [](const std::vector<double>& v, double scale = 1.0) {
    double m = 1.0;
    for (double x : v) m = std::max(m, scale * x);
    return m;
  };
  std::ostringstream os;
  os << "<div class=\"plots\">\n";
  if (surface && free) {
    os << fraction_plot_svg(
        {curve("free-space completeness", *it, *free), curve("surface coverage", *it, *surface)},
        "Completeness over mapping iterations", "mapping iteration");
    if (time)
      os << fraction_plot_svg({curve("free-space completeness", *time, *free),
                               curve("surface coverage", *time, *surface)},
                              "Completeness over time", "time (s)");
  }
  if (frontier)
    os << fraction_plot_svg({curve("frontier triangles", *it, *frontier)}, "Frontier",
                            "mapping iteration", max_of(*frontier));
  if (targets)
    os << fraction_plot_svg({curve("view targets selected", *it, *targets)}, "View targets",
                            "mapping iteration", max_of(*targets));
  if (success)
    os << fraction_plot_svg({curve("planning success rate", *it, *success)}, "Planning success",
                            "mapping iteration");
  if (update)
    os << fraction_plot_svg({curve("view-selection update (ms)", *it, *update, 1e3)},
                            "Update time (ms)", "mapping iteration", max_of(*update, 1e3));
  if (near && std::any_of(near->begin(), near->end(), [](double v) { return v >= 0; }))
    os << fraction_plot_svg({curve("frontier within 3 cm of likely-changed surface", *it, *near)},
                            "Near-object frontier (paper §7.3)", "mapping iteration",
                            max_of(*near));
  os << "</div>\n";
  return os.str();
}

// Objects of an object run (objects.json): the table, and (id, mesh file) for the viewer.
struct ObjectEntry {
  std::string id;
  std::string mesh;
};
std::vector<ObjectEntry> read_objects(const fs::path& file, std::string& table_html) {
  const YAML::Node doc = read_json(file);
  std::vector<ObjectEntry> out;
  const YAML::Node objects = doc["objects"];
  if (!objects || !objects.IsSequence()) fail(file, "expected an array \"objects\"");
  std::ostringstream os;
  os << "<table id=\"objects\"><tr><th>id</th><th>centroid (m)</th><th>area (m²)</th>"
        "<th>triangles</th><th>frontier triangles</th><th>complete</th></tr>\n";
  for (const YAML::Node& o : objects) {
    if (!o.IsMap() || !o["id"] || !o["mesh"]) fail(file, "expected objects with id and mesh");
    ObjectEntry e{o["id"].Scalar(), o["mesh"].Scalar()};
    std::string centroid;
    if (o["centroid_m"] && o["centroid_m"].IsSequence())
      for (const YAML::Node& c : o["centroid_m"])
        centroid += (centroid.empty() ? "" : ", ") + cell_text(c);
    auto field = [&o](const char* key) { return o[key] ? cell_text(o[key]) : std::string(); };
    os << "<tr data-object=\"" << xml_escaped(e.id) << "\"><td>" << xml_escaped(e.id) << "</td><td>"
       << xml_escaped(centroid) << "</td><td>" << xml_escaped(field("area_m2")) << "</td><td>"
       << xml_escaped(field("triangles")) << "</td><td>" << xml_escaped(field("frontier_triangles"))
       << "</td><td>" << xml_escaped(field("complete")) << "</td></tr>\n";
    out.push_back(std::move(e));
  }
  os << "</table>\n";
  const YAML::Node removed = doc["removed_regions"];
  if (removed && removed.IsSequence())
    os << "<p>Removed regions (background surface seen to be gone): " << removed.size()
       << " (removed.ply).</p>\n";
  table_html = os.str();
  return out;
}

// report/data.js: what the viewer shows, as one assignment.
std::string viewer_data_js(const fs::path& dir, const std::vector<ObjectEntry>& objects) {
  std::ostringstream os;
  os << "window.VANTAGE_REPORT_DATA = {\n\"path_m\": [";
  const CsvTable series =
      fs::exists(dir / "series.csv") ? read_csv(dir / "series.csv") : CsvTable{};
  if (series.column("x_m")) {
    const auto xyz = numeric_columns(series, dir / "series.csv", {"x_m", "y_m", "z_m"});
    for (std::size_t i = 0; i < xyz[0].size(); ++i)
      os << (i ? "," : "") << json_number(xyz[0][i]) << ',' << json_number(xyz[1][i]) << ','
         << json_number(xyz[2][i]);
  }
  os << "],\n\"views\": [";
  if (fs::exists(dir / "view_targets.csv")) {
    const CsvTable views = read_csv(dir / "view_targets.csv");
    const auto v = numeric_columns(views, dir / "view_targets.csv",
                                   {"camera_x_m", "camera_y_m", "camera_z_m", "qw", "qx", "qy",
                                    "qz", "target_x_m", "target_y_m", "target_z_m"});
    for (std::size_t r = 0; r < v[0].size(); ++r) {
      os << (r ? "," : "") << "[";
      for (std::size_t k = 0; k < v.size(); ++k) os << (k ? "," : "") << json_number(v[k][r]);
      os << "]";
    }
  }
  os << "],\n\"objects\": [";
  for (std::size_t i = 0; i < objects.size(); ++i)
    os << (i ? "," : "") << "{\"id\": " << json_quoted(objects[i].id)
       << ", \"file\": " << json_quoted(objects[i].mesh) << "}";
  os << "],\n\"files\": {";
  std::vector<std::string> files = {"final_map.ply", "unobserved.ply"};
  for (const ObjectEntry& o : objects) files.push_back(o.mesh);
  bool first = true;
  for (const std::string& f : files) {
    if (!fs::exists(dir / f)) continue;
    os << (first ? "" : ",") << "\n"
       << json_quoted(f) << ": \"" << base64_encoded(read_file(dir / f)) << "\"";
    first = false;
  }
  os << "\n}\n};\n";
  return os.str();
}

// The report's static files: three.js, OrbitControls, the viewer.
void write_report_scripts(const fs::path& report_dir) {
  fs::create_directories(report_dir);
  const fs::path three = three_js_dir();
  for (const auto& [from, to] :
       {std::pair{three / "three.min.js", "three.min.js"},
        std::pair{three / "examples/js/controls/OrbitControls.js", "OrbitControls.js"}}) {
    if (!fs::exists(from))
      fail(from, "not found: the report's viewer needs three.js (Debian package libjs-three)");
    write_file_atomically(report_dir / to, read_file(from));
  }
  write_file_atomically(report_dir / "viewer.js", report_assets::kViewerJs);
}

std::string page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         xml_escaped(title) + "</title>\n<style>\n" + std::string(report_assets::kReportCss) +
         "</style>\n</head>\n<body>\n";
}

// The links to the folder's files that exist.
std::string files_html(const fs::path& dir, const std::vector<std::string>& names) {
  std::string out = "<p class=\"files\">Files:";
  for (const std::string& n : names)
    if (fs::exists(dir / n))
      out += " <a href=\"" + xml_escaped(n) + "\">" + xml_escaped(n) + "</a>";
  return out + "</p>\n";
}

std::string scalar_or(const YAML::Node& map, const char* key, const std::string& fallback = "") {
  return map[key] && map[key].IsScalar() ? map[key].Scalar() : fallback;
}

// A markdown table line "| a | b |" into its cells.
std::vector<std::string> markdown_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// table.md as HTML: headings, paragraphs and tables (the subset experiment_table_md writes).
std::string markdown_html(const std::string& markdown) {
  std::istringstream in(markdown);
  std::ostringstream os;
  std::string line;
  bool in_table = false, header_row = false;
  while (std::getline(in, line)) {
    const bool table_line = !line.empty() && line[0] == '|';
    if (in_table && !table_line) {
      os << "</table>\n";
      in_table = false;
    }
    if (table_line) {
      if (!in_table) {
        os << "<table class=\"paper\">\n";
        in_table = true;
        header_row = true;
      }
      if (line.find("---") != std::string::npos) continue;  // the alignment row
      os << "<tr>";
      for (const std::string& c : markdown_cells(line))
        os << (header_row ? "<th>" : "<td>") << xml_escaped(c) << (header_row ? "</th>" : "</td>");
      os << "</tr>\n";
      header_row = false;
    } else if (line.rfind("#", 0) == 0) {
      const auto level = std::min<std::size_t>(line.find_first_not_of('#'), 4);
      std::string tag = "h";
      tag += std::to_string(level + 1);
      const std::size_t text = line.find_first_not_of("# ");
      os << "<" << tag << ">" << xml_escaped(text == std::string::npos ? "" : line.substr(text))
         << "</" << tag << ">\n";
    } else if (!line.empty()) {
      os << "<p>" << xml_escaped(line) << "</p>\n";
    }
  }
  if (in_table) os << "</table>\n";
  return os.str();
}

}  // namespace

fs::path three_js_dir() {
  if (const char* env = std::getenv("VANTAGE_THREE_JS_DIR"); env != nullptr && *env != '\0')
    return env;
  return "/usr/share/javascript/three";
}

std::string base64_encoded(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16 |
                            static_cast<std::uint8_t>(bytes[i + 1]) << 8 |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void write_run_report(const fs::path& dir) {
  write_run_report(dir, read_file(dir / "metrics.json"));
}

void write_run_report(const fs::path& dir, const std::string& metrics_json) {
  const YAML::Node metrics = parse_json(metrics_json, dir / "metrics.json");
  std::string objects_table;
  std::vector<ObjectEntry> objects;
  if (fs::exists(dir / "objects.json")) objects = read_objects(dir / "objects.json", objects_table);
  write_report_scripts(dir / "report");
  write_file_atomically(dir / "report" / "data.js", viewer_data_js(dir, objects));

  const std::string config = scalar_or(metrics, "config", dir.filename().string());
  const std::string title = "Vantage: " + config + " (" + scalar_or(metrics, "valuation") + ")";
  std::ostringstream os;
  os << page_head(title) << "<h1>" << xml_escaped(title) << "</h1>\n<p class=\"summary\">";
  // The figures a reader looks for first, those the folder's metrics.json has.
  bool first = true;
  for (const auto& [key, label] :
       {std::pair{"scene", "scene"}, std::pair{"robot", "robot"}, std::pair{"executor", "executor"},
        std::pair{"seed", "seed"}, std::pair{"terminated_because", "terminated"},
        std::pair{"surface_coverage", "surface coverage"},
        std::pair{"free_space_completeness", "free-space completeness"}}) {
    const std::string text = cell_text(metrics[key]);
    if (text.empty()) continue;
    os << (first ? "" : "; ") << label << " <b data-summary=\"" << key << "\">" << xml_escaped(text)
       << "</b>";
    first = false;
  }
  os << ".</p>\n";
  os << "<div class=\"top\">\n<section class=\"viewer-box\">\n<h2>Map</h2>\n"
     << "<div id=\"viewer\"></div>\n<div id=\"toggles\">\n";
  auto toggle = [&os](const std::string& id, const std::string& label, bool on = true) {
    os << "<label><input type=\"checkbox\" id=\"toggle-" << id << "\"" << (on ? " checked" : "")
       << "> " << label << "</label>\n";
  };
  toggle("surface", "surface");
  toggle("frontier", "<span class=\"swatch frontier\"></span>frontier");
  toggle("unobserved", "<span class=\"swatch unobserved\"></span>unobserved ground truth");
  toggle("path", "<span class=\"swatch path\"></span>camera path");
  toggle("views", "<span class=\"swatch views\"></span>view targets");
  toggle("ceiling", "cut the ceiling");
  for (const ObjectEntry& o : objects)
    toggle("object-" + o.id, "<span class=\"swatch\" data-object-swatch=\"" + xml_escaped(o.id) +
                                 "\"></span>object " + xml_escaped(o.id));
  os << "</div>\n<p id=\"viewer-status\">Loading the map…</p>\n"
     << "<p class=\"hint\">Drag to orbit, right-drag to pan, wheel to zoom.</p>\n</section>\n"
     << "<section class=\"metrics-box\">\n<h2>Metrics</h2>\n"
     << "<p>From <a href=\"metrics.json\">metrics.json</a>.</p>\n"
     << metrics_table_html(metrics) << "</section>\n</div>\n";
  if (!objects_table.empty())
    os << "<section>\n<h2>Objects</h2>\n<p>From <a href=\"objects.json\">objects.json</a>.</p>\n"
       << objects_table << "</section>\n";
  if (fs::exists(dir / "series.csv"))
    os << "<section>\n<h2>Over the run</h2>\n<p>From <a href=\"series.csv\">series.csv</a>.</p>\n"
       << plots_html(dir / "series.csv") << "</section>\n";
  if (fs::exists(dir / "config.yaml"))
    os << "<section>\n<h2>Config</h2>\n<pre id=\"config\">"
       << xml_escaped(read_file(dir / "config.yaml")) << "</pre>\n</section>\n";
  os << "<section>\n"
     << files_html(dir, {"metrics.json", "series.csv", "view_targets.csv", "config.yaml",
                         "final_map.ply", "unobserved.ply", "map.vmap", "render.png",
                         "completeness.svg", "objects.json", "background.ply", "removed.ply"})
     << "</section>\n"
     << "<script src=\"report/three.min.js\"></script>\n"
     << "<script src=\"report/OrbitControls.js\"></script>\n"
     << "<script src=\"report/data.js\"></script>\n"
     << "<script src=\"report/viewer.js\"></script>\n</body>\n</html>\n";
  write_file_atomically(dir / "report.html", os.str());
}

void write_report_then_metrics(const fs::path& dir, const std::string& metrics_json) {
  std::string report_error;
  try {
    write_run_report(dir, metrics_json);
  } catch (const std::exception& e) {
    report_error = e.what();
  }
  write_file_atomically(dir / "metrics.json", metrics_json);
  if (!report_error.empty()) throw std::runtime_error("report.html: " + report_error);
}

// In a suite of exactly two valuations, the completed runs that differ only in their valuation
// (the same config, seed and tag): the second valuation's distance, virtual runtime and view
// targets over the first's, per pair and their medians. Empty when there is no such pair.
std::string paired_runs_html(const CsvTable& runs, const fs::path& file) {
  const auto run = runs.column("run"), status = runs.column("status"),
             valuation = runs.column("valuation");
  if (!run || !status || !valuation) return "";
  std::vector<std::string> valuations;  // in the order of runs.csv
  for (const auto& row : runs.rows)
    if (std::find(valuations.begin(), valuations.end(), row[*valuation]) == valuations.end())
      valuations.push_back(row[*valuation]);
  if (valuations.size() != 2) return "";
  const std::array<const char*, 3> figures = {"distance_traveled_m", "runtime_virtual_s",
                                              "view_targets"};
  std::array<std::vector<double>, 3> value;  // per figure, per row of runs.csv
  for (std::size_t f = 0; f < figures.size(); ++f) {
    auto column = numeric_column(runs, file, figures[f]);
    if (!column) return "";
    value[f] = std::move(*column);
  }
  // A run's name is <config>-<valuation>-s<seed>[-<tag>]: without its valuation, the pair's key.
  std::map<std::string, std::array<std::optional<std::size_t>, 2>> pairs;  // rows of runs.csv
  for (std::size_t r = 0; r < runs.rows.size(); ++r) {
    const auto& row = runs.rows[r];
    if (row[*status] != "done") continue;
    const std::string& name = row[*run];
    const std::string infix = "-" + row[*valuation] + "-";
    const std::size_t at = name.find(infix);
    if (at == std::string::npos) continue;
    const std::string key = name.substr(0, at) + "-" + name.substr(at + infix.size());
    pairs[key][row[*valuation] == valuations[0] ? 0 : 1] = r;
  }
  std::ostringstream rows;
  std::array<std::vector<double>, 3> ratios;
  for (const auto& [key, pair] : pairs) {
    if (!pair[0] || !pair[1]) continue;
    rows << "<tr><td>" << xml_escaped(key) << "</td>";
    for (std::size_t f = 0; f < figures.size(); ++f) {
      const double a = value[f][*pair[0]], b = value[f][*pair[1]];
      const double ratio = a > 0.0 ? b / a : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(ratio)) ratios[f].push_back(ratio);
      rows << "<td>" << format_number(a) << "</td><td>" << format_number(b) << "</td><td>"
           << format_number(std::round(ratio * 1000.0) / 1000.0) << "</td>";
    }
    rows << "</tr>\n";
  }
  if (ratios[0].empty()) return "";
  std::ostringstream os;
  os << "<section>\n<h2>Paired runs: " << xml_escaped(valuations[1]) << " over "
     << xml_escaped(valuations[0]) << "</h2>\n<table id=\"pairs\">\n<tr><th>runs</th>";
  for (const char* f : figures)
    for (const std::string& v : {valuations[0], valuations[1], std::string("ratio")})
      os << "<th>" << xml_escaped(std::string(f) + ", " + v) << "</th>";
  os << "</tr>\n" << rows.str() << "<tr><td>median of " << ratios[0].size() << "</td>";
  for (auto& r : ratios) {
    std::sort(r.begin(), r.end());
    const std::size_t n = r.size();
    const double median = n == 0  ? std::numeric_limits<double>::quiet_NaN()
                          : n % 2 ? r[n / 2]
                                  : 0.5 * (r[n / 2 - 1] + r[n / 2]);
    os << "<td></td><td></td><td>" << format_number(std::round(median * 1000.0) / 1000.0)
       << "</td>";
  }
  os << "</tr>\n</table>\n</section>\n";
  return os.str();
}

void write_experiment_html_report(const fs::path& dir) {
  const fs::path runs_file = dir / "runs.csv";
  const CsvTable runs = read_csv(runs_file);
  const std::string name = dir.filename().string();
  std::ostringstream os;
  os << page_head("Vantage experiment: " + name) << "<h1>Vantage experiment: " << xml_escaped(name)
     << "</h1>\n";
  if (fs::exists(dir / "table.md"))
    os << "<section>\n" << markdown_html(read_file(dir / "table.md")) << "</section>\n";
  const std::vector<std::string> columns = {"group",
                                            "status",
                                            "surface_coverage",
                                            "free_space_completeness",
                                            "runtime_virtual_s",
                                            "distance_traveled_m",
                                            "view_targets",
                                            "planning_success_rate",
                                            "avg_update_time_s",
                                            "terminated_because"};
  const auto run_col = runs.column("run");
  if (!run_col) fail(runs_file, "expected a column run");
  os << "<section>\n<h2>Runs</h2>\n<p>From <a href=\"runs.csv\">runs.csv</a>; each run's "
        "name links to its report.</p>\n<table id=\"runs\">\n<tr><th>run</th>";
  std::vector<std::optional<std::size_t>> index;
  for (const std::string& c : columns) {
    os << "<th>" << xml_escaped(c) << "</th>";
    index.push_back(runs.column(c));
  }
  os << "</tr>\n";
  for (const auto& row : runs.rows) {
    const std::string& run = row[*run_col];
    const std::string report = "runs/" + run + "/report.html";
    os << "<tr data-run=\"" << xml_escaped(run) << "\"><td>";
    if (fs::exists(dir / report)) {
      os << "<a href=\"" << xml_escaped(report) << "\">" << xml_escaped(run) << "</a>";
    } else {
      os << xml_escaped(run);
    }
    os << "</td>";
    for (const auto& i : index) {
      std::string text = i ? row[*i] : "";
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (!text.empty() && *end == '\0' && text.find('.') != std::string::npos)
        text = format_number(v);
      os << "<td>" << xml_escaped(text) << "</td>";
    }
    os << "</tr>\n";
  }
  os << "</table>\n</section>\n"
     << paired_runs_html(runs, runs_file) << "<section class=\"plots\">\n";
  for (const char* svg : {"completeness.svg", "coverage_distance.svg", "objects_frontier.svg"})
    if (fs::exists(dir / svg)) os << "<img src=\"" << svg << "\" alt=\"" << svg << "\">\n";
  os << "</section>\n" << files_html(dir, {"table.md", "runs.csv"}) << "</body>\n</html>\n";
  write_file_atomically(dir / "report.html", os.str());
}

int report_command(const fs::path& dir, std::ostream& out, std::ostream& err) {
  try {
    if (fs::exists(dir / "metrics.json")) {
      write_run_report(dir);
    } else if (fs::exists(dir / "runs.csv")) {
      if (fs::is_directory(dir / "runs")) {
        for (const auto& e : fs::directory_iterator(dir / "runs"))
          if (fs::exists(e.path() / "metrics.json")) write_run_report(e.path());
      }
      write_experiment_html_report(dir);
    } else {
      err << "vantage report: " << dir.string()
          << ": expected a results folder (metrics.json) or an experiment folder (runs.csv)\n";
      return 2;
    }
  } catch (const std::exception& e) {
    err << "vantage report: " << e.what() << "\n";
    return 2;
  }
  out << (dir / "report.html").string() << "\n";
  return 0;
}

}  // namespace vantage::controller

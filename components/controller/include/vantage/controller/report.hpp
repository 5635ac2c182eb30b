// report.html: a results folder to look at in a browser, opened from disk (no server, no
// network). Built from the files alone, so `vantage report DIR` rebuilds it for any results
// folder: a run's (metrics.json; series.csv, view_targets.csv, config.yaml, final_map.ply,
// unobserved.ply, objects.json and objects/*.ply where present) or an experiment's (table.md,
// runs.csv, runs/<name>/). A run's report holds the metrics table, the plots (inline SVG), the
// config and a three.js viewer of the map; report/ beside it holds three.js and OrbitControls
// (copied from Debian's libjs-three), the viewer and the data it shows as a script (a page opened
// from disk may load scripts, not files): the PLY files as the run wrote them, base64-encoded.
// Each file is written atomically, report.html last. Errors are std::runtime_error naming the
// file: missing, unreadable or corrupt (with its line), or not writable.
// Thread safety: distinct folders may be reported from distinct threads.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>

namespace vantage::controller {

// A run's folder: needs metrics.json; leaves out what the other files would show when absent.
void write_run_report(const std::filesystem::path& dir);
// The same with metrics.json's text given: write_results() writes the report before
// metrics.json, which vouches for every file of the folder, the report's too.
void write_run_report(const std::filesystem::path& dir, const std::string& metrics_json);
// The end of a run's results: the report, then metrics.json (written even when the report
// fails: three.js missing must not cost the run its results), then the report's error if any,
// as std::runtime_error "report.html: <why>".
void write_report_then_metrics(const std::filesystem::path& dir, const std::string& metrics_json);
// An experiment's folder: table.md's tables, one row per run of runs.csv with a link to its
// runs/<name>/report.html (where it exists), completeness.svg and objects_frontier.svg.
void write_experiment_html_report(const std::filesystem::path& dir);

// `vantage report DIR`: rebuilds the report of a run's folder, or of an experiment's (each run's
// first, then the experiment's). Prints the path of report.html; exit 0, or 2 with a one-line
// error.
int report_command(const std::filesystem::path& dir, std::ostream& out, std::ostream& err);

// Where three.min.js and examples/js/controls/OrbitControls.js are read from: Debian's
// libjs-three, /usr/share/javascript/three unless VANTAGE_THREE_JS_DIR says otherwise.
std::filesystem::path three_js_dir();

// RFC 4648 base64 with padding.
std::string base64_encoded(std::string_view bytes);

}  // namespace vantage::controller

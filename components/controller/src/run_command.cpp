#include "vantage/controller/run_command.hpp"

#include <iomanip>
#include <iostream>

#include "vantage/common/file_io.hpp"
#include "vantage/common/yaml_reader.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/runtime/stop_signal.hpp"

namespace vantage::controller {

int run_command(const RunCommandOptions& options, std::ostream& out, std::ostream& err) {
  RunConfig config;
  try {
    config = load_run_config(options.config, options.overrides);
  } catch (const std::exception& e) {
    err << "vantage run: " << e.what() << "\n";
    return 2;
  }
  const std::filesystem::path dir =
      options.out_dir.empty() ? timestamped_results_dir(config.name) : options.out_dir;
  try {
    prepare_output_dir(dir);  // before the run, which may take hours
  } catch (const std::exception& e) {
    err << "vantage run: " << e.what() << "\n";
    return 2;
  }

  ProgressCallback progress;
  if (options.progress == ProgressStyle::kJsonl) {
    progress = [&out](const SeriesRow& r) { out << row_json(r) << "\n" << std::flush; };
  } else if (options.progress == ProgressStyle::kStatusLine) {
    progress = [&err](const SeriesRow& r) {
      err << "\r" << std::fixed << std::setprecision(1) << "iter " << r.iteration << "  t "
          << r.virtual_time_s << " s  coverage " << std::setprecision(3) << r.surface_coverage
          << "  free " << r.free_space_completeness << "  frontier " << r.frontier_triangles
          << std::setprecision(1) << "  dist " << r.distance_traveled_m << " m  targets "
          << r.view_targets << "  plan ok " << std::setprecision(0)
          << 100.0 * r.planning_success_rate << " %   " << std::flush;
    };
  }

  runtime::install_stop_signal_handlers();
  RunOutcome outcome;
  try {
    outcome = run_closed_loop(config, progress);
  } catch (const ConfigError& e) {
    err << "vantage run: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "vantage run: " << config.file.string() << ": " << e.what() << "\n";
    return 2;
  }
  if (options.progress == ProgressStyle::kStatusLine) err << "\n";
  try {
    write_results(dir, outcome);
  } catch (const std::exception& e) {
    err << "vantage run: cannot write results: " << e.what() << "\n";
    return 1;
  }
  const Metrics& m = outcome.metrics;
  if (options.progress != ProgressStyle::kQuiet && options.progress != ProgressStyle::kJsonl) {
    out << std::fixed << std::setprecision(3) << "terminated: " << m.terminated_because
        << "\n  iterations " << m.iterations << ", virtual " << std::setprecision(1)
        << m.runtime_virtual_s << " s, wall " << m.runtime_wall_s << " s\n  surface coverage "
        << std::setprecision(4) << m.surface_coverage << ", free-space completeness "
        << m.free_space_completeness << "\n  distance " << std::setprecision(1)
        << m.distance_traveled_m << " m, view targets " << m.view_targets << ", planning success "
        << std::setprecision(1) << 100.0 * m.planning_success_rate << " %, avg update "
        << std::setprecision(2) << 1000.0 * m.avg_update_time_s << " ms\n  results in "
        << dir.string() << "\n  report: " << (dir / "report.html").string() << "\n";
  }
  if (outcome.run.status == runtime::RunStatus::kFailed) {
    err << "vantage run: " << outcome.run.error << "\n";
    return 1;
  }
  if (outcome.run.status == runtime::RunStatus::kInterrupted) {
    return runtime::exit_code(outcome.run);
  }
  return 0;
}

}  // namespace vantage::controller

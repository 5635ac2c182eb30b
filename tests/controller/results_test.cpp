#include "vantage/controller/results.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <random>
#include <sstream>

#include "child_process.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/run_command.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kReduced = "tests/controller/data/reduced_simenv1.yaml";

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::remove_all(dir);
  return dir;
}

bool is_temporary(const std::filesystem::path& p) {
  return p.filename().string().find(".tmp-") != std::string::npos;
}

std::vector<std::filesystem::path> files_under(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::exists(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir));
  return files;
}

bool has_temporary(const std::filesystem::path& dir) {
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (is_temporary(it->path())) return true;
  }
  return false;
}

// A writer killed (SIGKILL) while writing the results leaves only complete files under their
// final names (each one byte-identical to a complete write), and no metrics.json unless every
// file is there; the next writer removes the dead one's temporaries. Half the kills come at a
// random moment of the writing, half the moment a temporary appears (most of a pass is spent
// computing bytes, with no file open: random kills alone rarely hit a write in progress under
// the sanitizers).
TEST(ResultsTest, KilledWritersLeaveOnlyCompleteFiles) {
  const auto ref = fresh_dir("vantage_results_ref");
  const auto victim = fresh_dir("vantage_results_victim");
  std::mt19937 rng(7);
  // One pass over the results takes 0.1-0.2 s here (about a second under ASan); the writer
  // repeats it.
  std::uniform_int_distribution<int> delay_us(0, 250000);
  int kills_mid_write = 0, kills_before_metrics = 0;
  constexpr int kKills = 16;
  for (int k = 0; k < kKills; ++k) {
    std::filesystem::remove_all(victim);
    testing::ChildProcess child;
    ASSERT_TRUE(child.start({VANTAGE_RESULTS_WRITER, kReduced.string(), ref.string(),
                             victim.string(), "limits.max_iterations=40"},
                            fresh_dir("vantage_results_writer") += ".log"));
    ASSERT_TRUE(testing::eventually(
        [&] { return child.log().find("ready") != std::string::npos || !child.running(); }, 120))
        << child.log();
    ASSERT_TRUE(child.running()) << child.log();
    if (k % 2 == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    } else {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (!has_temporary(victim) && std::chrono::steady_clock::now() < give_up) {
      }
    }
    child.signal(SIGKILL);
    ASSERT_EQ(child.wait(10.0), 128 + SIGKILL);

    bool temporaries = false;
    for (const auto& f : files_under(victim)) {
      if (is_temporary(f)) {
        temporaries = true;
        continue;
      }
      ASSERT_TRUE(std::filesystem::exists(ref / f)) << f;
      EXPECT_EQ(read_file(victim / f), read_file(ref / f)) << f << " after kill " << k;
    }
    kills_mid_write += temporaries ? 1 : 0;
    if (std::filesystem::exists(victim / "metrics.json")) {
      for (const auto& f : files_under(ref))
        EXPECT_TRUE(std::filesystem::exists(victim / f)) << f << " missing beside metrics.json";
    } else {
      ++kills_before_metrics;
    }
    prepare_output_dir(victim);
    for (const auto& f : files_under(victim)) EXPECT_FALSE(is_temporary(f)) << f;
  }
  // The kills must have hit writes in progress, or the test checked nothing.
  EXPECT_GT(kills_mid_write, kKills / 4);
  std::cout << kills_mid_write << " of " << kKills << " kills hit a file being written, "
            << kills_before_metrics << " left no metrics.json\n";
}

// A folder that cannot take results is reported before the run starts (nothing is mapped).
TEST(ResultsTest, UnwritableOutputDirFailsBeforeTheRun) {
  for (const std::filesystem::path dir : {"/proc/nope", "/dev/null/results"}) {
    std::ostringstream out, err;
    EXPECT_EQ(run_command({kReduced, {}, dir, ProgressStyle::kJsonl}, out, err), 2);
    EXPECT_TRUE(out.str().empty()) << "progress was printed: the run started";
    EXPECT_NE(err.str().find(dir.string() + ": cannot write results: "), std::string::npos)
        << err.str();
    const std::string message = err.str();
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  }
}

// Out of space while writing (RLIMIT_FSIZE stands in for a full disk): a one-line error naming
// the file, no temporary left behind, no metrics.json, and the complete files untouched.
TEST(ResultsTest, FullDiskIsAOneLineErrorAndLeavesNoPartialFile) {
  const auto dir = fresh_dir("vantage_results_full");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  std::ostringstream out, err;
  int rc = 0;
  {
    // series.csv of 40 iterations fits; the map file and mesh do not.
    rlimit small = old;
    small.rlim_cur = 16 * 1024;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    rc =
        run_command({kReduced, {"limits.max_iterations=40"}, dir, ProgressStyle::kQuiet}, out, err);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  }
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.str().find("vantage run: cannot write results: " + dir.string()), std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("File too large"), std::string::npos) << err.str();
  const std::string message = err.str();
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.json"));
  for (const auto& f : files_under(dir)) {
    EXPECT_FALSE(is_temporary(f)) << f;
    EXPECT_LE(std::filesystem::file_size(dir / f), 16u * 1024u) << f;
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "series.csv"));
  const std::string csv = read_file(dir / "series.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_NE(csv.find("\n39,"), std::string::npos) << "the last iteration's row";
}

}  // namespace
}  // namespace vantage::controller

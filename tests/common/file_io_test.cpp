#include "vantage/common/file_io.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

namespace vantage {
namespace {

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_file_io_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(FileIoTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  const auto p = dir_ / "out.txt";
  write_file_atomically(p, "first");
  write_file_atomically(p, "second");
  EXPECT_EQ(read_file(p), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(FileIoTest, WriteIntoMissingDirectoryNamesThePath) {
  try {
    write_file_atomically(dir_ / "no" / "such" / "f.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("f.txt: cannot write"), std::string::npos);
  }
}

// A write that runs out of space (RLIMIT_FSIZE stands in for a full disk) throws naming the
// file, removes its temporary and leaves the file it would have replaced as it was.
TEST_F(FileIoTest, WriteThatRunsOutOfSpaceKeepsTheOldFile) {
  const auto p = dir_ / "out.bin";
  write_file_atomically(p, "complete");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    write_file_atomically(p, std::string(64 * 1024, 'x'));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(error, p.string() + ": cannot write: File too large");
  EXPECT_EQ(read_file(p), "complete");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

// prepare_output_dir: creates the folder, removes the temporaries of dead writers only, and
// names the folder when it cannot take files.
TEST_F(FileIoTest, PrepareOutputDirRemovesOnlyDeadWritersTemporaries) {
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const auto out = dir_ / "results" / "run";
  std::filesystem::create_directories(out / "objects");
  const auto stale = out / "objects" / ("object_1.ply.tmp-" + std::to_string(dead));
  const auto mine = out / ("metrics.json.tmp-" + std::to_string(::getpid()));
  const auto kept = out / "notes.tmp-draft";
  for (const auto& f : {stale, mine, kept}) write_file_atomically(f, "partial");
  prepare_output_dir(out);
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(mine));
  EXPECT_TRUE(std::filesystem::exists(kept));
  EXPECT_FALSE(std::filesystem::exists(out / ".write-probe"));

  prepare_output_dir(dir_ / "new" / "nested");
  EXPECT_TRUE(std::filesystem::is_directory(dir_ / "new" / "nested"));
  const auto file = dir_ / "a_file";
  write_file_atomically(file, "x");
  try {
    prepare_output_dir(file);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": cannot write results: ", 0), 0u)
        << e.what();
  }
}

TEST_F(FileIoTest, PngRoundTrip) {
  const int w = 7, h = 5;
  std::vector<Rgb8> px(w * h);
  for (int i = 0; i < w * h; ++i) {
    px[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), 9};
  }
  write_png_rgb8(dir_ / "a.png", w, h, px);
  int rw = 0, rh = 0;
  EXPECT_EQ(read_png_rgb8(dir_ / "a.png", rw, rh), px);
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  std::vector<std::uint16_t> depth(w * h, 1234);
  EXPECT_NO_THROW(write_png_gray16(dir_ / "d.png", w, h, depth));
  EXPECT_THROW(write_png_rgb8(dir_ / "bad.png", w, h + 1, px), std::invalid_argument);
  EXPECT_THROW(read_png_rgb8(dir_ / "missing.png", rw, rh), std::runtime_error);
}

TEST_F(FileIoTest, TurboColormapEnds) {
  const Rgb8 lo = turbo_colormap(0.0), hi = turbo_colormap(1.0), mid = turbo_colormap(0.5);
  EXPECT_LT(lo[0], 80);    // dark blue-ish at 0
  EXPECT_GT(hi[0], 100);   // dark red at 1
  EXPECT_GT(mid[1], 180);  // bright green-yellow in the middle
  EXPECT_EQ(turbo_colormap(-5.0), lo);
  EXPECT_EQ(turbo_colormap(std::numeric_limits<double>::quiet_NaN()), lo);
}

}  // namespace
}  // namespace vantage

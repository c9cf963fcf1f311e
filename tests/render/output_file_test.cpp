// Output files of render/: whole or absent, and a failed write says why.
#include "render/output_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "tests/fixture.h"

namespace hush {
namespace {

namespace fs = std::filesystem;

// Makes the temporary file of `target` a link to /dev/full, where every write
// fails with ENOSPC as on a full disk.
void FillTheDisk(const fs::path& target) { fs::create_symlink("/dev/full", PartialPath(target)); }

// The message of the runtime_error `write` throws, "" when it throws none.
template <typename Write>
std::string ErrorOf(Write write) {
  try {
    write();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFile, APngIsWrittenWholeUnderItsName) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "image.png";
  const cv::Mat image(12, 16, CV_8UC3, cv::Scalar(10, 200, 30));
  WritePng(path, image);
  const cv::Mat back = cv::imread(path.string());
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  EXPECT_FALSE(fs::exists(PartialPath(path)));
}

TEST(OutputFile, AFullDiskFailsAPngWithTheReasonAndLeavesNothing) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "heatmap.png";
  FillTheDisk(path);
  const std::string error =
      ErrorOf([&] { WritePng(path, cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3))); });
  EXPECT_NE(error.find(PartialPath(path).string()), std::string::npos) << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::symlink_status(PartialPath(path))));
}

TEST(OutputFile, AFullDiskFailsATableWithTheReasonAndLeavesNothing) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "plot.dat";
  FillTheDisk(path);
  const std::string error = ErrorOf([&] { WriteText(path, "x y\n1 2\n"); });
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(path));
}

// A PNG another library wrote (PLplot) is checked before it is committed: a
// truncated one is an error that names the target, and is removed.
TEST(OutputFile, AWrittenPngIsCheckedWholeBeforeItIsCommitted) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "plot.png";
  const fs::path written = PartialPath(path);
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), png));
  std::ofstream(written, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  EXPECT_NO_THROW(CheckWrittenPng(written, path));
  std::ofstream(written, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()),
             static_cast<std::streamsize>(png.size() / 2));
  const std::string error = ErrorOf([&] { CheckWrittenPng(written, path); });
  EXPECT_EQ(error, "cannot write " + path.string() + ": the PNG is incomplete");
  EXPECT_FALSE(fs::exists(written));
}

TEST(OutputFile, AMissingDirectoryFailsWithTheReason) {
  testing::TempDir dir;
  const std::string error = ErrorOf([&] { WriteText(dir.path() / "no" / "plot.dat", "x\n"); });
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
}

}  // namespace
}  // namespace hush

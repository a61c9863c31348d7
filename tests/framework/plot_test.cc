#include "cgda/plot.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cgda/error.h"

namespace cgda::plot {
namespace {

namespace fs = std::filesystem;

int count_color(const cv::Mat& img, std::array<unsigned char, 3> rgb) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const auto p = img.at<cv::Vec3b>(r, c);
      n += p[2] == rgb[0] && p[1] == rgb[1] && p[0] == rgb[2];
    }
  return n;
}

TEST(Plot, WritesAPngWithEverySeriesDrawn) {
  const auto file = fs::temp_directory_path() / "cgda_plot_test.png";
  Chart a{"painted", "goal", "%", {}};
  a.series.push_back({"model", {0, 1, 2, 3}, {0, 20, 50, 90}, color(0), true, true});
  a.series.push_back({"oet", {0, 1, 2, 3}, {0, 25, 55, 95}, color(1), true, false});
  Chart b{"second", "goal", "N", {{"fz", {0, 1}, {-30, 0}, color(2), false, false}}};
  write_png({a, b}, file, 800, 300);
  const cv::Mat img = cv::imread(file.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 600);
  EXPECT_GT(count_color(img, color(1)), 100);
  EXPECT_GT(count_color(img, color(2)), 50);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp.png"));
  fs::remove(file);
}

TEST(Plot, ANonRegularFileIsRefusedAndLeftAlone) {
  const auto folder = fs::temp_directory_path() / ("cgda_plot_folder_" + std::to_string(::getpid()));
  fs::create_directories(folder / "inside");
  Chart a{"a", "x", "y", {{"s", {0, 1}, {0, 1}, color(0), true, false}}};
  try {
    write_png({a}, folder);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              folder.string() + ": cannot write the plot: it is a directory; expected a regular file or none");
  }
  EXPECT_TRUE(fs::is_directory(folder / "inside"));
  fs::remove_all(folder);
}

TEST(Plot, NonFinitePointsAreAnErrorAndLeaveNoFile) {
  const auto file = fs::temp_directory_path() / "cgda_plot_nan.png";
  fs::remove(file);
  Chart a{"bad", "x", "y", {{"s", {0, 1}, {0, std::nan("")}, color(0), true, false}}};
  EXPECT_THROW(write_png({a}, file), Error);
  EXPECT_FALSE(fs::exists(file));
}

}  // namespace
}  // namespace cgda::plot

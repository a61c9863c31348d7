#include "cgda/plot.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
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

// A chart with a band, a dashed line, rings and a mark, as cgda-experiment
// draws them.
Chart banded() {
  Chart a{"paint: painted <%> & more", "goal", "painted [%]", {}};
  a.series.push_back({"model", {1, 2, 3}, {0, 50, 90}, color(0), true, true});
  Series band{"oet mean ± sd", {1, 2, 3}, {0, 48, 88}, color(1), false, false};
  band.line = false;
  band.band_low = {0, 40, 80};
  band.band_high = {0, 56, 96};
  a.series.push_back(band);
  Series rings{"retries", {2, 2}, {30, 35}, color(1), true, false};
  rings.line = false;
  rings.hollow = true;
  a.series.push_back(rings);
  a.marks.push_back({1.5, "intervention"});
  a.note = "Bands: mean ± sd over seeds 1–3";
  return a;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Plot, SvgIsAWellFormedDocumentWithBandsDashesRingsAndMarks) {
  const std::string svg = to_svg({banded(), banded()}, 800, 300);
  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find("width=\"800\" height=\"600\""), std::string::npos);
  // Every element closed: each line is one self-closed element or a text,
  // and the groups balance.
  EXPECT_EQ(count(svg, "<g>"), 2u);
  EXPECT_EQ(count(svg, "</g>"), 2u);
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
  // One band polygon per chart, filled translucent in the series' colour.
  EXPECT_EQ(count(svg, "<polygon class=\"band\""), 2u);
  EXPECT_NE(svg.find("fill=\"#d62728\" fill-opacity=\"0.18\""), std::string::npos);
  // Dashed: the model's line and its legend swatch, and the mark (per chart).
  EXPECT_EQ(count(svg, "stroke-dasharray"), 6u);
  EXPECT_NE(svg.find("stroke=\"#000000\" stroke-width=\"2\" stroke-dasharray=\"7 5\"/>"), std::string::npos);
  // Rings: white circles with a coloured outline; the mark: a dashed line and its label.
  EXPECT_GE(count(svg, "fill=\"white\" stroke=\"#d62728\""), 4u);
  EXPECT_EQ(count(svg, ">intervention</text>"), 2u);
  // Text is escaped and keeps its Unicode.
  EXPECT_NE(svg.find(">paint: painted &lt;%&gt; &amp; more</text>"), std::string::npos);
  EXPECT_NE(svg.find(">Bands: mean ± sd over seeds 1–3</text>"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(Plot, WriteSvgWritesTheDocumentAndPngDrawsTheBand) {
  const auto dir = fs::temp_directory_path() / ("cgda_plot_svg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_svg({banded()}, dir / "a.svg", 800, 300);
  std::ifstream in(dir / "a.svg");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, to_svg({banded()}, 800, 300));
  write_png({banded()}, dir / "a.png", 800, 300);
  const cv::Mat img = cv::imread((dir / "a.png").string());
  ASSERT_FALSE(img.empty());
  // The band: pixels tinted with the series' red over white (0.18 of it).
  int tinted = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const auto p = img.at<cv::Vec3b>(r, c);
      tinted += p[2] > 245 && p[1] > 220 && p[1] < 240 && p[0] > 220 && p[0] < 240;
    }
  EXPECT_GT(tinted, 300);
  fs::remove_all(dir);
}

TEST(Plot, ABandOfAnotherSizeIsAnError) {
  Chart a = banded();
  a.series[1].band_low.pop_back();
  EXPECT_THROW(to_svg({a}), Error);
  EXPECT_THROW(write_png({a}, fs::temp_directory_path() / "cgda_plot_badband.png"), Error);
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

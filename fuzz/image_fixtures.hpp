#pragma once
// The images the folder-dataset fuzz targets' lists can name: good 8x6 colour and depth PNGs and
// the usual bad ones (truncated, 8-bit depth, wrong size, four channels, not an image). The seed
// corpora name these files; mutations reach the others.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace pgdvio::fuzz {

inline void write_image_fixtures(const std::filesystem::path& root, const std::string& color_dir,
                                 const std::string& depth_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(root / color_dir);
  fs::create_directories(root / depth_dir);
  const cv::Mat color(6, 8, CV_8UC3, cv::Scalar(40, 120, 200));
  const cv::Mat gray(6, 8, CV_8UC1, cv::Scalar(90));
  const cv::Mat rgba(6, 8, CV_8UC4, cv::Scalar(1, 2, 3, 255));
  const cv::Mat depth(6, 8, CV_16UC1, cv::Scalar(1500));
  const cv::Mat depth8(6, 8, CV_8UC1, cv::Scalar(15));
  const cv::Mat big(12, 16, CV_16UC1, cv::Scalar(1500));
  cv::imwrite((root / color_dir / "1.png").string(), color);
  cv::imwrite((root / color_dir / "2.png").string(), color);
  cv::imwrite((root / color_dir / "g.png").string(), gray);
  cv::imwrite((root / color_dir / "a.png").string(), rgba);
  cv::imwrite((root / depth_dir / "1.png").string(), depth);
  cv::imwrite((root / depth_dir / "2.png").string(), depth);
  cv::imwrite((root / depth_dir / "8.png").string(), depth8);
  cv::imwrite((root / depth_dir / "b.png").string(), big);
  // A PNG cut after its first 40 bytes, and a text file with an image's name.
  std::ifstream in(root / color_dir / "1.png", std::ios::binary);
  const std::vector<char> png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(root / color_dir / "t.png", std::ios::binary).write(png.data(), 40);
  std::ofstream(root / depth_dir / "t.png", std::ios::binary).write(png.data(), 40);
  std::ofstream(root / depth_dir / "x.png") << "not an image\n";
}

}  // namespace pgdvio::fuzz

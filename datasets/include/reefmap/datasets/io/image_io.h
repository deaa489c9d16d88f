#pragma once
// PNG I/O for the sequence format. Readers throw InputError naming the file; writers write to a
// temporary name and rename, so a crash never leaves a truncated image under the final name.

#include <filesystem>

#include <opencv2/core.hpp>

namespace reefmap {

// 8-bit colour PNG → CV_8UC3 in RGB order. A grey, palette or 16-bit PNG is an error naming
// its type (it is almost always a depth or label image listed as a colour frame).
cv::Mat ReadRgbImage(const std::filesystem::path& path);
// Any 8-bit image (grey, palette, colour) → CV_8UC3 in RGB order, for masks.
cv::Mat ReadMaskImage(const std::filesystem::path& path);
// 16-bit single-channel PNG of depth · scale → CV_32FC1 metres, float(raw / scale); 0 stays 0.
cv::Mat ReadDepthPng(const std::filesystem::path& path, double depth_scale);
// 16-bit single-channel PNG of class ids → CV_16UC1.
cv::Mat ReadLabelPng(const std::filesystem::path& path);

// Checks the size of a read image; the message names the file.
void CheckImageSize(const cv::Mat& image, int width, int height, const std::filesystem::path& path);

// RGB CV_8UC3 → PNG.
void WriteRgbPng(const std::filesystem::path& path, const cv::Mat& rgb);
// CV_32FC1 metres → 16-bit PNG of round(z · scale). Missing (≤0, NaN, inf) and values beyond
// 65535/scale are written as 0; returns the number of pixels clipped that way (excluding missing).
std::size_t WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m,
                          double depth_scale);
// CV_16UC1 → 16-bit PNG.
void WriteLabelPng(const std::filesystem::path& path, const cv::Mat& labels);

}  // namespace reefmap

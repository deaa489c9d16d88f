// Frames are read as PNG (colour frames also as JPEG), told by their first bytes: a file of any
// other format is refused before OpenCV picks a decoder for it, whatever its name.

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "reefmap/datasets/io/image_io.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;

void WriteBytes(const fs::path& file, const std::vector<unsigned char>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// OpenCV decodes these (BMP, TIFF, PGM, JPEG 2000, DICOM's preamble) whatever the file is called.
TEST(ImageFormats, OtherFormatsAreRefusedWhateverTheName) {
  TempDir dir;
  cv::Mat grey(4, 4, CV_8UC1, cv::Scalar(7)), colour(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  ASSERT_TRUE(cv::imwrite((dir / "a.bmp").string(), colour));
  ASSERT_TRUE(cv::imwrite((dir / "a.pgm").string(), grey));
  fs::rename(dir / "a.bmp", dir / "bmp.png");
  fs::rename(dir / "a.pgm", dir / "pgm.png");
  std::vector<unsigned char> dicom(132, 0);
  dicom[128] = 'D', dicom[129] = 'I', dicom[130] = 'C', dicom[131] = 'M';
  WriteBytes(dir / "dicom.png", dicom);
  WriteBytes(dir / "j2k.png", {0x00, 0x00, 0x00, 0x0C, 'j', 'P', ' ', ' ', 0x0D, 0x0A, 0x87, 0x0A});
  for (const char* name : {"bmp.png", "pgm.png", "dicom.png", "j2k.png"}) {
    SCOPED_TRACE(name);
    ExpectInputError([&] { ReadDepthPng(dir / name, 5000.0); }, {name, "not a PNG file"});
    ExpectInputError([&] { ReadLabelPng(dir / name); }, {name, "not a PNG file"});
    ExpectInputError([&] { ReadRgbImage(dir / name); }, {name, "not a PNG or JPEG file"});
  }
}

// A JPEG colour frame is read; a JPEG is never a depth or label image.
TEST(ImageFormats, JpegIsAColourFormatOnly) {
  TempDir dir;
  cv::Mat bgr(8, 8, CV_8UC3, cv::Scalar(30, 60, 90));
  ASSERT_TRUE(cv::imwrite((dir / "rgb.jpg").string(), bgr));
  const cv::Mat rgb = ReadRgbImage(dir / "rgb.jpg");
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_NEAR(rgb.at<cv::Vec3b>(4, 4)[0], 90, 3);  // RGB order: the red channel first
  ExpectInputError([&] { ReadDepthPng(dir / "rgb.jpg", 5000.0); }, {"rgb.jpg", "not a PNG file"});
  ExpectInputError([&] { ReadLabelPng(dir / "rgb.jpg"); }, {"rgb.jpg", "not a PNG file"});
}

}  // namespace
}  // namespace reefmap

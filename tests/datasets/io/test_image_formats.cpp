// Frames are read as PNG (colour frames also as JPEG), told by their first bytes: a file of any
// other format is refused before OpenCV picks a decoder for it, whatever its name.

#include <cstdint>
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

std::vector<unsigned char> PngBytes(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(".png", image, bytes));
  return bytes;
}

// Every reader says a missing file is missing, whatever its name promises, before anything else.
TEST(ImageFormats, AMissingFileIsReportedAsMissing) {
  TempDir dir;
  const fs::path missing = dir / "missing.png";
  ExpectInputError([&] { ReadRgbImage(missing); }, {"missing.png: file not found"});
  ExpectInputError([&] { ReadMaskImage(missing); }, {"missing.png: file not found"});
  ExpectInputError([&] { ReadDepthPng(missing, 5000.0); }, {"missing.png: file not found"});
  ExpectInputError([&] { ReadLabelPng(missing); }, {"missing.png: file not found"});
}

// A damaged PNG is named by what is wrong with its structure, before any decoder sees it; a
// PNG whose structure is whole but whose data is damaged is a decode error.
TEST(ImageFormats, DamagedPngsAreNamedBeforeDecodingAndDecodeErrorsLast) {
  TempDir dir;
  const std::vector<unsigned char> good = PngBytes(cv::Mat(16, 16, CV_16UC1, cv::Scalar(1234)));
  ASSERT_GT(good.size(), 57u);
  WriteBytes(dir / "good.png", good);
  EXPECT_EQ(ReadLabelPng(dir / "good.png").at<std::uint16_t>(3, 3), 1234);

  WriteBytes(dir / "short.png", {good.begin(), good.begin() + 20});
  ExpectInputError([&] { ReadLabelPng(dir / "short.png"); }, {"short.png: truncated PNG (20 bytes)"});
  std::vector<unsigned char> no_ihdr = good;
  no_ihdr[15] = 'X';
  WriteBytes(dir / "ihdr.png", no_ihdr);
  ExpectInputError([&] { ReadDepthPng(dir / "ihdr.png", 5000.0); },
                   {"ihdr.png: malformed PNG (the first chunk is not IHDR)"});
  WriteBytes(dir / "no_iend.png", {good.begin(), good.end() - 12});
  ExpectInputError([&] { ReadLabelPng(dir / "no_iend.png"); },
                   {"no_iend.png: truncated PNG (no IEND chunk at the end of the file)"});
  std::vector<unsigned char> huge = good;
  for (int at : {16, 20}) huge[at] = 0x00, huge[at + 1] = 0x01, huge[at + 2] = 0x86, huge[at + 3] = 0xA0;
  WriteBytes(dir / "huge.png", huge);
  ExpectInputError([&] { ReadMaskImage(dir / "huge.png"); },
                   {"huge.png: PNG of 100000x100000 = 10000000000 pixels is above the limit"});
  // Damaged image data (its checksum no longer matches), the structure intact.
  std::vector<unsigned char> damaged = good;
  for (std::size_t i = 45; i < damaged.size() - 12; ++i) damaged[i] ^= 0x5A;
  WriteBytes(dir / "damaged.png", damaged);
  ExpectInputError([&] { ReadLabelPng(dir / "damaged.png"); }, {"damaged.png: cannot decode image"});
}

// A colour frame's PNG type is checked before its data is decoded.
TEST(ImageFormats, AnRgbFrameOfTheWrongPngTypeIsNamedBeforeDecoding) {
  TempDir dir;
  std::vector<unsigned char> grey = PngBytes(cv::Mat(16, 16, CV_8UC1, cv::Scalar(9)));
  WriteBytes(dir / "grey.png", grey);
  ExpectInputError([&] { ReadRgbImage(dir / "grey.png"); },
                   {"grey.png: an rgb frame must be an 8-bit RGB PNG, this one is 8-bit grey"});
  EXPECT_EQ(ReadMaskImage(dir / "grey.png").type(), CV_8UC3);  // a mask may be grey
  for (std::size_t i = 45; i < grey.size() - 12; ++i) grey[i] ^= 0x5A;
  WriteBytes(dir / "grey_damaged.png", grey);
  ExpectInputError([&] { ReadRgbImage(dir / "grey_damaged.png"); }, {"this one is 8-bit grey"});
  ExpectInputError([&] { ReadMaskImage(dir / "grey_damaged.png"); }, {"cannot decode image"});
}

}  // namespace
}  // namespace reefmap

#include "reefmap/datasets/io/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reefmap/core/frame.h"
#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"

namespace reefmap {
namespace {

// The formats frames are read in, told by their first bytes: PNG for every image, and JPEG for
// colour images too. cv::imread would decode any format OpenCV knows (JPEG 2000, DICOM, TIFF,
// OpenEXR, …) whatever the file's name, and some of those decoders abort the process on a
// damaged file (found by fuzzing: a DICOM reader's assertion).
enum class Formats { kPng, kPngOrJpeg };

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};

using Bytes = std::vector<unsigned char>;

bool IsPng(const Bytes& bytes) {
  return bytes.size() >= 8 && std::equal(bytes.begin(), bytes.begin() + 8, kPngSignature);
}

void CheckFormat(const std::filesystem::path& path, const Bytes& head, Formats formats) {
  if (IsPng(head)) return;
  const bool jpeg = head.size() >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF;
  if (formats == Formats::kPngOrJpeg && jpeg) return;
  throw InputError(path.string() + ": not a " +
                   (formats == Formats::kPng ? "PNG file" : "PNG or JPEG file") +
                   " (its first bytes are not a " +
                   (formats == Formats::kPng ? "PNG signature)" : "PNG or JPEG signature)"));
}

// The bytes of an image file, read once: a missing file is reported as missing, a file whose
// first bytes are not of `formats` is refused before the rest of it is read. An unreadable
// file reads as no bytes (refused as not an image).
Bytes ReadImageBytes(const std::filesystem::path& path, Formats formats) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path.string() + ": file not found");
  }
  std::ifstream in(path, std::ios::binary);
  Bytes bytes(8);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  CheckFormat(path, bytes, formats);
  in.clear();
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(bytes.size())) {
    const std::size_t head = bytes.size();
    bytes.resize(static_cast<std::size_t>(size));
    in.seekg(static_cast<std::streamoff>(head));
    in.read(reinterpret_cast<char*>(bytes.data() + head), static_cast<std::streamsize>(size) - head);
    bytes.resize(head + static_cast<std::size_t>(in.gcount()));
  }
  return bytes;
}

cv::Mat Decode(const std::filesystem::path& path, const Bytes& bytes, int flags) {
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot decode image (" + e.what() + ")");
  }
  if (image.empty()) {
    throw InputError(path.string() + ": cannot decode image (unreadable, truncated or not PNG)");
  }
  return image;
}

struct PngHeader {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0;
  int colour_type = 0;  // 0 grey, 2 rgb, 3 palette, 4 grey + alpha, 6 rgba
};

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// The IHDR of a PNG file's bytes (nullopt when they are not PNG: CheckFormat decides then).
// Checks, before anything is decoded, that the file is complete (libpng accepts some truncated
// files and fills the missing rows; the IEND chunk tells) and that its size is within
// max_image_pixels (a small file can claim a huge image).
std::optional<PngHeader> InspectPng(const std::filesystem::path& path, const Bytes& bytes) {
  if (!IsPng(bytes)) return std::nullopt;
  const std::size_t size = bytes.size();
  if (size < 45) {
    throw InputError(path.string() + ": truncated PNG (" + std::to_string(size) + " bytes)");
  }
  const unsigned char* head = bytes.data();
  if (std::string(reinterpret_cast<const char*>(head + 12), 4) != "IHDR") {
    throw InputError(path.string() + ": malformed PNG (the first chunk is not IHDR)");
  }
  if (std::string(reinterpret_cast<const char*>(head + size - 8), 4) != "IEND") {
    throw InputError(path.string() + ": truncated PNG (no IEND chunk at the end of the file)");
  }
  PngHeader h;
  h.width = BigEndian32(head + 16);
  h.height = BigEndian32(head + 20);
  h.bit_depth = head[24];
  h.colour_type = head[25];
  const Status size_ok = CheckImageSizeLimit(h.width, h.height);
  if (!size_ok.ok()) throw InputError(path.string() + ": PNG of " + size_ok.message());
  return h;
}

// Reads `path` once and decodes it with `flags`. Errors come in this order: a missing file,
// a format its first bytes do not show, a damaged PNG structure, `check_png`'s (what the
// caller requires of the PNG's header), and last the decoder's.
cv::Mat ReadRaw(const std::filesystem::path& path, int flags, Formats formats,
                void (*check_png)(const std::filesystem::path&, const PngHeader&) = nullptr) {
  const Bytes bytes = ReadImageBytes(path, formats);
  const std::optional<PngHeader> png = InspectPng(path, bytes);
  if (png && check_png != nullptr) check_png(path, *png);
  return Decode(path, bytes, flags);
}

const char* PngColourTypeName(int colour_type) {
  switch (colour_type) {
    case 0: return "grey";
    case 2: return "RGB";
    case 3: return "palette";
    case 4: return "grey + alpha";
    case 6: return "RGBA";
  }
  return "unknown colour type";
}

// A colour frame is 8-bit RGB (or RGBA): a grey, palette or 16-bit file is almost always the
// wrong file (a depth or label image listed as rgb), and would be converted without a word.
void CheckRgbPng(const std::filesystem::path& path, const PngHeader& png) {
  if ((png.colour_type != 2 && png.colour_type != 6) || png.bit_depth != 8) {
    throw InputError(path.string() + ": an rgb frame must be an 8-bit RGB PNG, this one is " +
                     std::to_string(png.bit_depth) + "-bit " + PngColourTypeName(png.colour_type));
  }
}

void WriteAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  const std::filesystem::path tmp = path.string() + ".tmp.png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot write image (" + e.what() + ")");
  }
  if (!ok) throw InputError(path.string() + ": cannot write image");
  std::filesystem::rename(tmp, path);
}

}  // namespace

cv::Mat ReadRgbImage(const std::filesystem::path& path) {
  cv::Mat image = ReadRaw(path, cv::IMREAD_COLOR, Formats::kPngOrJpeg, CheckRgbPng);
  if (image.depth() != CV_8U) {
    throw InputError(path.string() + ": expected an 8-bit colour image");
  }
  cv::Mat rgb;
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat ReadMaskImage(const std::filesystem::path& path) {
  cv::Mat image = ReadRaw(path, cv::IMREAD_COLOR, Formats::kPngOrJpeg);
  if (image.depth() != CV_8U) throw InputError(path.string() + ": expected an 8-bit image");
  cv::Mat rgb;
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat ReadDepthPng(const std::filesystem::path& path, double depth_scale) {
  cv::Mat raw = ReadRaw(path, cv::IMREAD_UNCHANGED, Formats::kPng);
  if (raw.type() != CV_16UC1) {
    throw InputError(path.string() + ": depth must be a 16-bit single-channel PNG (got " +
                     std::to_string(raw.channels()) + " channel(s), " +
                     (raw.depth() == CV_8U ? "8" : "non-16") + "-bit)");
  }
  // float(raw / scale) in double: the value closest to the stored depth, so that writing
  // z = raw / scale and reading it back is bit-exact (multiplying by 1/scale is not).
  cv::Mat depth(raw.size(), CV_32FC1);
  for (int v = 0; v < raw.rows; ++v) {
    const std::uint16_t* in = raw.ptr<std::uint16_t>(v);
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < raw.cols; ++u) out[u] = static_cast<float>(in[u] / depth_scale);
  }
  return depth;
}

cv::Mat ReadLabelPng(const std::filesystem::path& path) {
  cv::Mat raw = ReadRaw(path, cv::IMREAD_UNCHANGED, Formats::kPng);
  if (raw.type() == CV_8UC1) {
    cv::Mat wide;
    raw.convertTo(wide, CV_16UC1);
    return wide;
  }
  if (raw.type() != CV_16UC1) {
    throw InputError(path.string() + ": labels must be a single-channel 16-bit (or 8-bit) PNG");
  }
  return raw;
}

void CheckImageSize(const cv::Mat& image, int width, int height, const std::filesystem::path& path) {
  if (image.cols != width || image.rows != height) {
    throw InputError(path.string() + ": image is " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + ", camera expects " + std::to_string(width) +
                     "x" + std::to_string(height));
  }
}

void WriteRgbPng(const std::filesystem::path& path, const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) throw InputError(path.string() + ": rgb image must be CV_8UC3");
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  WriteAtomically(path, bgr);
}

std::size_t WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m,
                          double depth_scale) {
  if (depth_m.type() != CV_32FC1) throw InputError(path.string() + ": depth must be CV_32FC1");
  cv::Mat raw(depth_m.size(), CV_16UC1);
  std::size_t clipped = 0;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    std::uint16_t* out = raw.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (!IsValidDepth(in[u])) {
        out[u] = 0;
        continue;
      }
      const double scaled = std::round(static_cast<double>(in[u]) * depth_scale);
      if (scaled > 65535.0) {
        out[u] = 0;
        ++clipped;
      } else {
        out[u] = static_cast<std::uint16_t>(scaled);
      }
    }
  }
  WriteAtomically(path, raw);
  return clipped;
}

void WriteLabelPng(const std::filesystem::path& path, const cv::Mat& labels) {
  if (labels.type() != CV_16UC1) throw InputError(path.string() + ": labels must be CV_16UC1");
  WriteAtomically(path, labels);
}

}  // namespace reefmap

#include "reefmap/datasets/io/npy_io.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/quoted_bytes.h"

namespace reefmap {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

bool HostIsLittleEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

template <typename T>
T FromLittleEndian(const unsigned char* bytes) {
  unsigned char buffer[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    buffer[i] = HostIsLittleEndian() ? bytes[i] : bytes[sizeof(T) - 1 - i];
  }
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return value;
}

template <typename T>
void AppendLittleEndian(T value, std::string* out) {
  unsigned char buffer[sizeof(T)];
  std::memcpy(buffer, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out->push_back(char(HostIsLittleEndian() ? buffer[i] : buffer[sizeof(T) - 1 - i]));
  }
}

// The header is a Python dict literal: {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }
class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::filesystem::path& path)
      : text_(text), path_(path) {}

  void Parse(std::string* descr, bool* fortran_order, std::vector<std::size_t>* shape) {
    bool have_descr = false, have_order = false, have_shape = false;
    Expect('{');
    while (true) {
      SkipSpace();
      if (Peek() == '}') {
        ++pos_;
        break;
      }
      const std::string key = QuotedString();
      Expect(':');
      bool* seen = nullptr;
      if (key == "descr") {
        *descr = QuotedString();
        seen = &have_descr;
      } else if (key == "fortran_order") {
        *fortran_order = Boolean();
        seen = &have_order;
      } else if (key == "shape") {
        *shape = Tuple();
        seen = &have_shape;
      } else {
        Fail("unexpected key '" + QuoteBytes(key) + "'");
      }
      if (*seen) Fail("duplicate key '" + QuoteBytes(key) + "'");
      *seen = true;
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
      } else if (Peek() != '}') {
        Fail("expected ',' or '}'");
      }
    }
    SkipSpace();
    if (pos_ != text_.size()) Fail("text after the closing '}'");
    if (!have_descr || !have_order || !have_shape) {
      Fail("needs the keys 'descr', 'fortran_order' and 'shape'");
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    // The header near the fault, not all of it: a damaged header can be 64 KiB of anything.
    const std::size_t from = pos_ > 40 ? pos_ - 40 : 0;
    throw InputError(path_.string() + ": malformed .npy header (" + QuoteBytes(what) +
                     " at character " + std::to_string(pos_) + "): " + (from > 0 ? "…" : "") +
                     QuoteBytes(text_, from));
  }
  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\t')) {
      ++pos_;
    }
  }
  void Expect(char c) {
    SkipSpace();
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string QuotedString() {
    SkipSpace();
    const char quote = Peek();
    if (quote != '\'' && quote != '"') Fail("expected a quoted string");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string::npos) Fail("unterminated string");
    std::string s = text_.substr(pos_ + 1, end - pos_ - 1);
    pos_ = end + 1;
    return s;
  }
  bool Boolean() {
    SkipSpace();
    if (text_.compare(pos_, 4, "True") == 0) {
      pos_ += 4;
      return true;
    }
    if (text_.compare(pos_, 5, "False") == 0) {
      pos_ += 5;
      return false;
    }
    Fail("expected True or False");
  }
  std::vector<std::size_t> Tuple() {
    Expect('(');
    std::vector<std::size_t> values;
    while (true) {
      SkipSpace();
      if (Peek() == ')') {
        ++pos_;
        return values;
      }
      if (!(Peek() >= '0' && Peek() <= '9')) Fail("expected a non-negative integer");
      std::size_t v = 0;
      while (Peek() >= '0' && Peek() <= '9') {
        const std::size_t digit = std::size_t(Peek() - '0');
        if (v > (std::numeric_limits<std::size_t>::max() - digit) / 10) Fail("dimension too large");
        v = v * 10 + digit;
        ++pos_;
      }
      values.push_back(v);
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
      } else if (Peek() != ')') {
        Fail("expected ',' or ')'");
      }
    }
  }

  const std::string& text_;
  const std::filesystem::path& path_;
  std::size_t pos_ = 0;
};

std::string ShapeTuple(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

// Element count of `shape`, or nullopt on overflow.
std::optional<std::size_t> ElementCount(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) return std::nullopt;
    n *= d;
  }
  return n;
}

template <typename T>
void WriteNpyImpl(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
                  const std::vector<T>& values, const char* descr) {
  const auto count = ElementCount(shape);
  if (!count || *count != values.size()) {
    throw InputError(path.string() + ": " + std::to_string(values.size()) +
                     " values do not fill the shape " + ShapeTuple(shape));
  }
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': " +
                       ShapeTuple(shape) + ", }";
  // Magic, version and length take 10 bytes; pad with spaces so the data starts 64-aligned.
  const std::size_t unpadded = kMagicSize + 4 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  if (header.size() > 0xFFFF) throw InputError(path.string() + ": shape too long for .npy 1.0");
  std::string bytes(kMagic, kMagicSize);
  bytes.push_back(char(1));
  bytes.push_back(char(0));
  AppendLittleEndian(std::uint16_t(header.size()), &bytes);
  bytes += header;
  bytes.reserve(bytes.size() + values.size() * sizeof(T));
  for (T v : values) AppendLittleEndian(v, &bytes);

  const std::filesystem::path tmp = path.string() + ".tmp.npy";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) throw InputError(path.string() + ": cannot write .npy file");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

std::string NpyArray::ShapeText() const { return ShapeTuple(shape); }

NpyArray ReadNpy(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string() + ": .npy file not found");
  }
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw InputError(path.string() + ": cannot read .npy file");

  unsigned char prefix[kMagicSize + 2];
  if (!in.read(reinterpret_cast<char*>(prefix), sizeof(prefix)) ||
      std::memcmp(prefix, kMagic, kMagicSize) != 0) {
    throw InputError(path.string() + ": not a NumPy .npy file (no \\x93NUMPY magic)");
  }
  const int major = prefix[kMagicSize], minor = prefix[kMagicSize + 1];
  if (major < 1 || major > 3 || minor != 0) {
    throw InputError(path.string() + ": unsupported .npy format version " + std::to_string(major) +
                     "." + std::to_string(minor) + " (1.0, 2.0 and 3.0 are read)");
  }
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  unsigned char length[4];
  if (!in.read(reinterpret_cast<char*>(length), std::streamsize(length_bytes))) {
    throw InputError(path.string() + ": truncated .npy header");
  }
  const std::size_t header_size = major == 1 ? FromLittleEndian<std::uint16_t>(length)
                                             : FromLittleEndian<std::uint32_t>(length);
  const std::size_t data_offset = kMagicSize + 2 + length_bytes + header_size;
  if (header_size == 0 || data_offset > file_size) {
    throw InputError(path.string() + ": truncated .npy header");
  }
  std::string header(header_size, '\0');
  if (!in.read(header.data(), std::streamsize(header_size))) {
    throw InputError(path.string() + ": truncated .npy header");
  }

  NpyArray array;
  std::string descr;
  bool fortran_order = false;
  HeaderParser(header, path).Parse(&descr, &fortran_order, &array.shape);
  std::size_t item_size = 0;
  if (descr == "<f4") {
    array.dtype = NpyDtype::kFloat32;
    item_size = 4;
  } else if (descr == "<f8") {
    array.dtype = NpyDtype::kFloat64;
    item_size = 8;
  } else if (descr == ">f4" || descr == ">f8") {
    throw InputError(path.string() + ": big-endian dtype '" + QuoteBytes(descr) +
                     "' is not supported (save with dtype '<f4' or '<f8')");
  } else {
    throw InputError(path.string() + ": dtype '" + QuoteBytes(descr) +
                     "' is not supported (expected float32 '<f4' or float64 '<f8')");
  }
  if (fortran_order) {
    throw InputError(path.string() + ": Fortran-order arrays are not supported (save a C-order "
                     "array, e.g. np.ascontiguousarray)");
  }
  const auto count = ElementCount(array.shape);
  if (!count || *count > std::numeric_limits<std::size_t>::max() / item_size) {
    throw InputError(path.string() + ": shape " + array.ShapeText() + " is too large");
  }
  const std::uintmax_t expected = std::uintmax_t(*count) * item_size;
  const std::uintmax_t available = file_size - data_offset;
  if (available != expected) {
    throw InputError(path.string() + ": " + (available < expected ? "truncated" : "trailing") +
                     " data: shape " + array.ShapeText() + " needs " + std::to_string(expected) +
                     " bytes, the file holds " + std::to_string(available));
  }

  std::vector<unsigned char> raw(static_cast<std::size_t>(expected));
  if (!in.read(reinterpret_cast<char*>(raw.data()), std::streamsize(raw.size()))) {
    throw InputError(path.string() + ": cannot read the .npy data");
  }
  array.values.resize(*count);
  if (array.dtype == NpyDtype::kFloat32) {
    for (std::size_t i = 0; i < *count; ++i) array.values[i] = FromLittleEndian<float>(&raw[4 * i]);
  } else {
    for (std::size_t i = 0; i < *count; ++i) {
      const double d = FromLittleEndian<double>(&raw[8 * i]);
      constexpr double kMax = std::numeric_limits<float>::max();
      array.values[i] = d > kMax    ? std::numeric_limits<float>::infinity()
                        : d < -kMax ? -std::numeric_limits<float>::infinity()
                                    : static_cast<float>(d);  // NaN stays NaN
    }
  }
  return array;
}

void WriteNpy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
              const std::vector<float>& values) {
  WriteNpyImpl(path, shape, values, "<f4");
}

void WriteNpy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
              const std::vector<double>& values) {
  WriteNpyImpl(path, shape, values, "<f8");
}

}  // namespace reefmap

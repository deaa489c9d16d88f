// The strict .npy reader and its writer (probability images from disk).

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/npy_io.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;

// The bytes np.save writes for a little-endian array: magic, version, header length, the dict
// padded with spaces to a multiple of 64 bytes and ended by '\n', then the raw data. Written
// here by hand, independently of WriteNpy.
std::string NumpyBytes(const std::string& dict, const std::string& data, int major = 1) {
  std::string header = dict;
  const std::size_t prefix = major == 1 ? 10 : 12;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += char(major);
  bytes += char(0);
  const std::uint32_t n = std::uint32_t(header.size());
  bytes += char(n & 0xFF);
  bytes += char((n >> 8) & 0xFF);
  if (major != 1) {
    bytes += char((n >> 16) & 0xFF);
    bytes += char((n >> 24) & 0xFF);
  }
  return bytes + header + data;
}

template <typename T>
std::string RawLittleEndian(const std::vector<T>& values) {  // the test host is little-endian
  std::string data(values.size() * sizeof(T), '\0');
  std::memcpy(data.data(), values.data(), data.size());
  return data;
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(NpyIo, ReadsWhatNumpySaveWrites) {
  TempDir dir;
  // np.save("a.npy", np.arange(6, dtype=np.float32).reshape(1, 2, 3))
  WriteBytes(dir / "a.npy",
             NumpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }",
                        RawLittleEndian<float>({0, 1, 2, 3, 4, 5})));
  const NpyArray a = ReadNpy(dir / "a.npy");
  EXPECT_EQ(a.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(a.values, (std::vector<float>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(a.ShapeText(), "(1, 2, 3)");

  // float64, version 2.0, 1-D shape "(3,)" and keys in another order.
  WriteBytes(dir / "b.npy",
             NumpyBytes("{'shape': (3,), 'fortran_order': False, 'descr': '<f8'}",
                        RawLittleEndian<double>({0.25, -1e300, 1e-3}), 2));
  const NpyArray b = ReadNpy(dir / "b.npy");
  EXPECT_EQ(b.dtype, NpyDtype::kFloat64);
  EXPECT_EQ(b.shape, std::vector<std::size_t>{3});
  EXPECT_EQ(b.values[0], 0.25f);
  EXPECT_EQ(b.values[1], -std::numeric_limits<float>::infinity()) << "beyond the float range";
  EXPECT_EQ(b.values[2], 1e-3f);
}

TEST(NpyIo, WriterRoundTripsFloat32AndFloat64) {
  TempDir dir;
  std::vector<float> f(4 * 3 * 2);
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = float(i) * 0.125f - 1.0f;
  f[5] = std::numeric_limits<float>::quiet_NaN();
  WriteNpy(dir / "f.npy", {4, 3, 2}, f);
  const NpyArray a = ReadNpy(dir / "f.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{4, 3, 2}));
  ASSERT_EQ(a.values.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(a.values[i]));
    } else {
      EXPECT_EQ(a.values[i], f[i]) << i;
    }
  }
  // The header is 64-byte aligned, as numpy requires since 1.14.
  const std::uintmax_t size = fs::file_size(dir / "f.npy");
  EXPECT_EQ((size - f.size() * 4) % 64, 0u);

  WriteNpy(dir / "d.npy", {2, 2}, std::vector<double>{0.1, 0.2, 0.3, 0.4});
  const NpyArray d = ReadNpy(dir / "d.npy");
  EXPECT_EQ(d.dtype, NpyDtype::kFloat64);
  EXPECT_EQ(d.values, (std::vector<float>{0.1f, 0.2f, 0.3f, 0.4f}));
  ExpectInputError([&] { WriteNpy(dir / "x.npy", {2, 3}, std::vector<float>(5)); },
                   {"x.npy", "5 values", "(2, 3)"});
  EXPECT_FALSE(fs::exists(dir / "x.npy"));
}

TEST(NpyIo, RefusesWhatItCannotReadExactly) {
  TempDir dir;
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }";
  const std::string data = RawLittleEndian<float>({1, 2, 3, 4});
  // Writes `bytes` as `name` and expects ReadNpy to throw a message naming the file and holding
  // every fragment.
  auto expect = [&](const std::string& name, const std::string& bytes,
                    const std::vector<std::string>& fragments) {
    SCOPED_TRACE(name);
    WriteBytes(dir / name, bytes);
    try {
      ReadNpy(dir / name);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find((dir / name).string()), std::string::npos) << message;
      for (const std::string& f : fragments) {
        EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
      }
    }
  };
  ExpectInputError([&] { ReadNpy(dir / "missing.npy"); }, {"missing.npy", "not found"});
  expect("magic.npy", "PK\x03\x04 a zip file, not an npy", {"not a NumPy .npy file"});
  std::string v4 = NumpyBytes(dict, data);
  v4[6] = 4;
  expect("version.npy", v4, {"unsupported .npy format version 4.0"});
  expect("int.npy", NumpyBytes("{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }", data),
         {"dtype '<i4' is not supported"});
  expect("big.npy", NumpyBytes("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 2), }", data),
         {"big-endian"});
  expect("fortran.npy", NumpyBytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }", data),
         {"Fortran-order"});
  expect("truncated.npy", NumpyBytes(dict, data.substr(0, 12)),
         {"truncated data", "needs 16 bytes", "holds 12"});
  expect("trailing.npy", NumpyBytes(dict, data + "xx"), {"trailing data"});
  expect("noshape.npy", NumpyBytes("{'descr': '<f4', 'fortran_order': False, }", data),
         {"malformed .npy header", "'shape'"});
  expect("badshape.npy", NumpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, -2), }", data),
         {"malformed .npy header", "non-negative integer"});
  expect("extra.npy", NumpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), 'x': 1}", data),
         {"unexpected key 'x'"});
  expect("header.npy", NumpyBytes(dict, data).substr(0, 20), {"truncated .npy header"});
}

}  // namespace
}  // namespace reefmap

// Damaged headers of binary files give short, printable messages and never huge allocations:
// a .npy header of 64 KiB of binary, a PLY header claiming billions of faces. QuoteBytes, the
// quoting every reader shares, against hand-written expectations; each reader that quotes the
// offending bytes (npy, PLY mesh, PLY map, TUM tokens) quotes binary as \xNN through it.

#include <string>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/npy_io.h"
#include "reefmap/datasets/io/quoted_bytes.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

TEST(QuoteBytes, PrintableAsciiStaysAndEveryOtherByteIsLowerCaseHex) {
  EXPECT_EQ(QuoteBytes("descr"), "descr");
  EXPECT_EQ(QuoteBytes(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(QuoteBytes("\x1f \x7e\x7f\x80\xff\n"), "\\x1f ~\\x7f\\x80\\xff\\x0a");
  EXPECT_EQ(QuoteBytes("\xc3\xa9"), "\\xc3\\xa9") << "UTF-8 is bytes too: a header is ASCII";
  EXPECT_EQ(QuoteBytes(""), "");
}

TEST(QuoteBytes, CutsAfterMaxCharsAndCountsTheRest) {
  EXPECT_EQ(QuoteBytes("abcdefghij", 0, 4), "abcd… (6 more bytes)");
  EXPECT_EQ(QuoteBytes("abcdefghij", 3, 4), "defg… (3 more bytes)");
  EXPECT_EQ(QuoteBytes("abcdefghij", 6, 4), "ghij") << "exactly to the end: nothing cut";
  EXPECT_EQ(QuoteBytes("abc", 7, 4), "") << "from past the end";
  EXPECT_EQ(QuoteBytes(std::string(200, 'x')).size(), 80u + std::string("… (120 more bytes)").size());
  // A cut byte counts as one byte, however many characters its quoted form takes.
  EXPECT_EQ(QuoteBytes(std::string(5, '\x01'), 0, 2), "\\x01\\x01… (3 more bytes)");
}

// Every reader that names offending header text quotes it, so none puts raw binary into a message.
TEST(DamagedHeaders, EveryReaderQuotesBinaryHeaderTextAsHex) {
  TempDir dir;
  const std::string junk = std::string("\x01\xfe", 2);
  WriteTextFile(dir / "mesh.ply", "ply\nformat binary_" + junk + " 1.0\nend_header\n");
  ExpectInputError([&] { ReadPlyMesh(dir / "mesh.ply"); }, {"mesh.ply", "binary_\\x01\\xfe"});
  WriteTextFile(dir / "map.ply", "ply\nformat binary_little_endian 1.0\nelement " + junk + "\nend_header\n");
  ExpectInputError([&] { ReadCloudPly(dir / "map.ply"); }, {"map.ply", "bad element line 'element \\x01\\xfe'"});
  WriteTextFile(dir / "rgb.txt", "1.0" + junk + " rgb/a.png\n");
  ExpectInputError([&] { ReadTumIndex(dir / "rgb.txt"); }, {"rgb.txt:1", "'1.0\\x01\\xfe'"});
}

TEST(DamagedHeaders, ANpyHeaderOfBinaryGivesAShortPrintableMessage) {
  TempDir dir;
  std::string header(0xFFF0, '\0');
  for (std::size_t i = 0; i < header.size(); ++i) header[i] = static_cast<char>((i * 131 + 7) % 256);
  header[0] = '{';
  std::string file = std::string("\x93NUMPY\x01\x00", 8);
  file.push_back(static_cast<char>(header.size() & 0xFF));
  file.push_back(static_cast<char>(header.size() >> 8));
  WriteTextFile(dir / "p.npy", file + header);
  try {
    ReadNpy(dir / "p.npy");
    FAIL() << "a damaged header must be an error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("p.npy: malformed .npy header"), std::string::npos) << message;
    EXPECT_LT(message.size(), 400u) << "the header near the fault, not 64 KiB of it";
    std::size_t control_bytes = 0;
    for (const char c : message) control_bytes += static_cast<unsigned char>(c) < 0x20u ? 1 : 0;
    EXPECT_EQ(control_bytes, 0u) << "the header's bytes are quoted as \\xNN: " << message.substr(0, 200);
  }
}

TEST(DamagedHeaders, APlyHeaderClaimingMoreThanTheFileHoldsFailsBeforeReading) {
  TempDir dir;
  WriteTextFile(dir / "m.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                "property float y\nproperty float z\nelement face 4000000000\n"
                "property list uchar int vertex_indices\nend_header\n" + std::string(36 + 13, '\0'));
  ExpectInputError([&] { ReadPlyMesh(dir / "m.ply"); }, {"m.ply", "face", "4000000000", "truncated or damaged"});
  ExpectInputError([&] { CheckPlyMeshFile(dir / "m.ply"); }, {"truncated or damaged"});
}

// An element without properties takes no bytes, so no count is too large for the file: the
// reader looped over 2·10^10 faces of a 607-byte file (found by fuzzing). It is refused.
TEST(DamagedHeaders, APlyElementWithoutPropertiesIsRefused) {
  TempDir dir;
  WriteTextFile(dir / "m.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                "property float y\nproperty float z\nelement face 20000000050\nend_header\n" +
                    std::string(36, '\0'));
  ExpectInputError([&] { ReadPlyMesh(dir / "m.ply"); },
                   {"m.ply", "face", "20000000050", "no properties"});
  ExpectInputError([&] { CheckPlyMeshFile(dir / "m.ply"); }, {"no properties"});
}

}  // namespace
}  // namespace reefmap

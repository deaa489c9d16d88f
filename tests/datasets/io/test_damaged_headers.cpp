// Damaged headers of binary files give short, printable messages and never huge allocations:
// a .npy header of 64 KiB of binary, a PLY header claiming billions of faces.

#include <string>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/npy_io.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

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

}  // namespace
}  // namespace reefmap

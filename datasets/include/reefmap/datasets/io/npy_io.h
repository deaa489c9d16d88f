#pragma once
// NumPy .npy files (format versions 1.0, 2.0 and 3.0, as np.save writes them): a strict reader
// of float32 / float64 little-endian C-order arrays — e.g. a CNN's per-class probabilities,
// shape (H, W, C) — and an atomic writer (version 1.0) for tests and tools.
//
// The reader refuses rather than guesses: another dtype, big-endian data, Fortran order, a
// malformed header, or a data section shorter or longer than the shape says is an InputError
// naming the file.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace reefmap {

enum class NpyDtype {
  kFloat32,  // '<f4'
  kFloat64,  // '<f8'
};

struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat32;  // as stored in the file
  std::vector<std::size_t> shape;       // C order (last index fastest); empty for a scalar
  // Every element, row-major, as float32: float64 files are rounded (values beyond the float
  // range become ±inf, NaN stays NaN).
  std::vector<float> values;

  // Shape as text, e.g. "(480, 640, 5)".
  std::string ShapeText() const;
};

// Throws InputError naming `path`: missing or unreadable file, not an .npy file, unsupported
// version, malformed header, dtype other than '<f4' / '<f8', fortran_order True, truncated data
// or trailing bytes.
NpyArray ReadNpy(const std::filesystem::path& path);

// Writes `values` (row-major, product of `shape` elements; checked) as '<f4' or '<f8'. Stages to
// a temporary name and renames, so a crash never leaves a truncated file under `path`.
void WriteNpy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
              const std::vector<float>& values);
void WriteNpy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
              const std::vector<double>& values);

}  // namespace reefmap

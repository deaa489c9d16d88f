#include "reefmap/datasets/mesh_io/surface_visibility_io.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "reefmap/core/status.h"

namespace reefmap {
namespace {

constexpr char kMagic[8] = {'R', 'M', 'V', 'I', 'S', 'I', 'B', '1'};
enum State : std::uint8_t { kNone = 0, kAll = 1, kPartial = 2 };

template <class T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Cursor {
 public:
  Cursor(const std::string& data, const std::filesystem::path& path) : data_(data), path_(path) {}
  template <class T>
  T Get(const char* what) {
    if (data_.size() - pos_ < sizeof(T)) {
      throw InputError(path_.string() + ": truncated (ends inside the " + what + " at byte " +
                       std::to_string(pos_) + ")");
    }
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  const std::string& data_;
  const std::filesystem::path& path_;
  std::size_t pos_ = 0;
};

}  // namespace

std::uint64_t MeshFingerprint(const TriangleMesh& mesh) {
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&h](const void* p, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= bytes[i];
      h *= 1099511628211ull;
    }
  };
  for (const Eigen::Vector3f& v : mesh.vertices) add(v.data(), 3 * sizeof(float));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const std::int32_t idx[3] = {t[0], t[1], t[2]};
    add(idx, sizeof(idx));
  }
  return h;
}

void WriteSurfaceVisibility(const SurfaceVisibility& visibility, const TriangleMesh& mesh,
                            const std::filesystem::path& path) {
  const std::size_t n = visibility.num_triangles();
  if (n != mesh.num_triangles()) {
    throw InputError(path.string() + ": visibility of " + std::to_string(n) +
                     " triangles for a mesh of " + std::to_string(mesh.num_triangles()));
  }
  std::string out(kMagic, sizeof(kMagic));
  Put<std::uint64_t>(&out, n);
  Put<std::uint64_t>(&out, MeshFingerprint(mesh));
  Put<double>(&out, visibility.cell_m());
  for (std::size_t t = 0; t < n; ++t) Put<std::uint32_t>(&out, visibility.level(t));
  std::uint64_t words = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const State s = visibility.Partial(t) ? kPartial : visibility.AnyVisible(t) ? kAll : kNone;
    Put<std::uint8_t>(&out, s);
    if (s == kPartial) words += (visibility.num_sub_triangles(t) + 63) / 64;
  }
  Put<std::uint64_t>(&out, words);
  for (std::size_t t = 0; t < n; ++t) {
    if (!visibility.Partial(t)) continue;
    const std::uint64_t count = (visibility.num_sub_triangles(t) + 63) / 64;
    const std::uint64_t* first = visibility.words().data() + visibility.word_begin(t);
    out.append(reinterpret_cast<const char*>(first), count * sizeof(std::uint64_t));
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!f) throw InputError(path.string() + ": cannot write");
}

SurfaceVisibility ReadSurfaceVisibility(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string() + ": cannot open the visible-surface file");
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(path.string() + ": not a reefmap visible-surface file (bad magic)");
  }
  Cursor in(data, path);
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) in.Get<char>("magic");
  const std::uint64_t n = in.Get<std::uint64_t>("header");
  if (n != mesh.num_triangles()) {
    throw InputError(path.string() + ": holds the visibility of " + std::to_string(n) +
                     " triangles, but the scene mesh has " + std::to_string(mesh.num_triangles()));
  }
  if (in.Get<std::uint64_t>("header") != MeshFingerprint(mesh)) {
    throw InputError(path.string() + ": was recorded for a different scene mesh (fingerprint "
                     "mismatch); regenerate the sequence");
  }
  const double cell_m = in.Get<double>("header");
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw InputError(path.string() + ": cell size " + std::to_string(cell_m) + " is not positive");
  }
  if (in.remaining() < n * 5) {
    throw InputError(path.string() + ": truncated (" + std::to_string(n) +
                     " triangles need " + std::to_string(n * 5) + " bytes of levels and states)");
  }
  std::vector<std::uint32_t> levels(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    levels[t] = in.Get<std::uint32_t>("levels");
    if (levels[t] < 1 || levels[t] > kMaxSubdivisionLevel) {
      throw InputError(path.string() + ": triangle " + std::to_string(t) + " has level " +
                       std::to_string(levels[t]) + " (1.." + std::to_string(kMaxSubdivisionLevel) + ")");
    }
  }
  std::vector<std::uint8_t> states(n);
  std::uint64_t expected_words = 0;
  for (std::uint64_t t = 0; t < n; ++t) {
    states[t] = in.Get<std::uint8_t>("states");
    if (states[t] > kPartial) {
      throw InputError(path.string() + ": triangle " + std::to_string(t) + " has state " +
                       std::to_string(states[t]) + " (0, 1 or 2)");
    }
    if (states[t] == kPartial) expected_words += (std::uint64_t{levels[t]} * levels[t] + 63) / 64;
  }
  const std::uint64_t stored_words = in.Get<std::uint64_t>("word count");
  if (stored_words != expected_words || in.remaining() != stored_words * sizeof(std::uint64_t)) {
    throw InputError(path.string() + ": " + std::to_string(stored_words) + " words announced, " +
                     std::to_string(expected_words) + " expected from the levels and " +
                     std::to_string(in.remaining() / sizeof(std::uint64_t)) + " present");
  }
  // Expand to every triangle's own words (full or empty ones written out) and let FromBits check
  // the bits and count them.
  std::vector<std::uint64_t> word_begin(n + 1, 0);
  for (std::uint64_t t = 0; t < n; ++t) {
    word_begin[t + 1] = word_begin[t] + (std::uint64_t{levels[t]} * levels[t] + 63) / 64;
  }
  std::vector<std::uint64_t> words(word_begin.back(), 0);
  for (std::uint64_t t = 0; t < n; ++t) {
    const std::uint64_t bits = std::uint64_t{levels[t]} * levels[t];
    const std::uint64_t count = (bits + 63) / 64;
    std::uint64_t* first = words.data() + word_begin[t];
    if (states[t] == kPartial) {
      for (std::uint64_t w = 0; w < count; ++w) first[w] = in.Get<std::uint64_t>("bits");
    } else if (states[t] == kAll) {
      for (std::uint64_t w = 0; w < count; ++w) first[w] = ~std::uint64_t{0};
      if (bits % 64 != 0) first[count - 1] = (std::uint64_t{1} << (bits % 64)) - 1;
    }
  }
  try {
    return SurfaceVisibility::FromBits(std::move(levels), word_begin, words, cell_m);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

}  // namespace reefmap

#include "reefmap/datasets/io/tum_files.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/quoted_bytes.h"

namespace reefmap {
namespace {

std::string Where(const std::filesystem::path& file, int line) {
  return file.string() + ":" + std::to_string(line);
}

}  // namespace

std::vector<std::vector<std::string>> ReadColumns(const std::filesystem::path& file,
                                                  std::size_t min_columns,
                                                  std::vector<int>* line_numbers) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": file not found or unreadable");
  std::vector<std::vector<std::string>> rows;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream tokens(text);
    std::vector<std::string> row;
    for (std::string t; tokens >> t;) row.push_back(t);
    if (row.size() < min_columns) {
      throw InputError(Where(file, line) + ": expected at least " + std::to_string(min_columns) +
                       " columns, found " + std::to_string(row.size()));
    }
    rows.push_back(std::move(row));
    if (line_numbers != nullptr) line_numbers->push_back(line);
  }
  return rows;
}

double ParseNumber(const std::string& token, const std::filesystem::path& file, int line,
                   const char* column) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != token.size()) {
    throw InputError(Where(file, line) + ": " + column + " '" + QuoteBytes(token) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError(Where(file, line) + ": " + column + " is " + QuoteBytes(token) + " (must be finite)");
  }
  return value;
}

namespace {

void CheckIncreasing(double previous, double current, int previous_line, int line,
                     const std::filesystem::path& file) {
  if (current <= previous) {
    std::ostringstream msg;
    msg << std::setprecision(17) << Where(file, line) << ": stamp " << current
        << (current == previous ? " duplicates" : " is earlier than") << " the stamp " << previous
        << " on line " << previous_line << " (stamps must increase strictly)";
    throw InputError(msg.str());
  }
}

}  // namespace

std::vector<StampedPath> ReadTumIndex(const std::filesystem::path& file) {
  std::vector<int> lines;
  const auto rows = ReadColumns(file, 2, &lines);
  std::vector<StampedPath> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    StampedPath e;
    e.stamp = ParseNumber(rows[i][0], file, lines[i], "stamp");
    e.path = rows[i][1];
    if (i > 0) CheckIncreasing(out.back().stamp, e.stamp, lines[i - 1], lines[i], file);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& file,
                                           const TrajectoryReadOptions& options) {
  static const char* kNames[8] = {"stamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  std::vector<int> lines;
  const auto rows = ReadColumns(file, 8, &lines);
  std::vector<StampedPose> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double v[8];
    for (int c = 0; c < 8; ++c) v[c] = ParseNumber(rows[i][c], file, lines[i], kNames[c]);
    const double norm_error = QuaternionNormError(v[4], v[5], v[6], v[7]);
    if (norm_error > options.max_quaternion_norm_error) {
      std::ostringstream msg;
      msg << Where(file, lines[i]) << ": quaternion (qx qy qz qw) has norm "
          << std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7])
          << ", expected a unit quaternion (tolerance " << options.max_quaternion_norm_error << ")";
      throw InputError(msg.str());
    }
    for (int c = 1; c <= 3; ++c) {
      if (std::abs(v[c]) > kMaxPositionM) {
        std::ostringstream msg;
        msg << Where(file, lines[i]) << ": " << kNames[c] << " is " << rows[i][c]
            << " m, beyond ±" << kMaxPositionM << " m of the origin (not a camera position)";
        throw InputError(msg.str());
      }
    }
    if (i > 0) CheckIncreasing(out.back().stamp, v[0], lines[i - 1], lines[i], file);
    out.push_back({v[0], FromTum(v[1], v[2], v[3], v[4], v[5], v[6], v[7])});
  }
  return out;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw InputError(path.string() + ": write failed (is the disk full?)");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw InputError(path.string() + ": cannot move the written file into place: " + ec.message());
  }
}

void WriteTumTrajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses,
                        bool full_precision) {
  std::ostringstream out;
  out << "# timestamp tx ty tz qx qy qz qw\n";
  if (!full_precision) out << std::fixed;
  for (const StampedPose& p : poses) {
    const auto t = ToTum(p.T);
    out << std::setprecision(full_precision ? 17 : 6) << p.stamp
        << std::setprecision(full_precision ? 17 : 9);
    for (double x : t) out << ' ' << x;
    out << '\n';
  }
  WriteFileAtomically(file, out.str());
}

void WriteTumIndex(const std::filesystem::path& file, const std::vector<StampedPath>& entries,
                   const std::string& header_comment) {
  std::ostringstream out;
  out << "# " << header_comment << "\n# timestamp filename\n" << std::fixed << std::setprecision(6);
  for (const StampedPath& e : entries) out << e.stamp << ' ' << e.path << '\n';
  WriteFileAtomically(file, out.str());
}

}  // namespace reefmap

#pragma once
// The semantic classes of a sequence or map: id, name and display colour.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reefmap/core/status.h"

namespace reefmap {

// Label id used for "no class / unknown" pixels in label images.
inline constexpr std::uint16_t kUnknownClassId = 0xFFFF;

struct ClassInfo {
  std::uint16_t id = 0;    // value stored in 16-bit label images
  std::string name;        // unique, e.g. "coral_branching"
  std::uint8_t r = 200, g = 200, b = 200;  // display colour
};

class ClassList {
 public:
  ClassList() = default;
  explicit ClassList(std::vector<ClassInfo> classes) : classes_(std::move(classes)) {}

  // Ids unique and < kUnknownClassId, names unique and non-empty.
  Status Validate() const;

  std::size_t size() const { return classes_.size(); }
  bool empty() const { return classes_.empty(); }
  const std::vector<ClassInfo>& classes() const { return classes_; }
  const ClassInfo& operator[](std::size_t index) const { return classes_[index]; }
  void Add(ClassInfo info) { classes_.push_back(std::move(info)); }

  // Position of a class in the list (its dense index), or nullopt.
  std::optional<std::size_t> IndexOfId(std::uint16_t id) const;
  std::optional<std::size_t> IndexOfName(const std::string& name) const;
  bool ContainsId(std::uint16_t id) const { return IndexOfId(id).has_value(); }

  // Largest id + 1 (0 for an empty list): size of a dense id → index lookup table.
  std::size_t IdSpan() const;

  bool operator==(const ClassList& other) const;

 private:
  std::vector<ClassInfo> classes_;
};

}  // namespace reefmap

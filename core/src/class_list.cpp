#include "reefmap/core/class_list.h"

#include <algorithm>
#include <set>

namespace reefmap {

Status ClassList::Validate() const {
  std::set<std::uint16_t> ids;
  std::set<std::string> names;
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    const ClassInfo& c = classes_[i];
    const std::string where = "classes[" + std::to_string(i) + "]";
    if (c.id == kUnknownClassId) {
      return Status::Error(where + ".id: " + std::to_string(kUnknownClassId) +
                           " is reserved for unknown pixels");
    }
    if (c.name.empty()) return Status::Error(where + ".name: must not be empty");
    if (!ids.insert(c.id).second) {
      return Status::Error(where + ".id: duplicate class id " + std::to_string(c.id));
    }
    if (!names.insert(c.name).second) {
      return Status::Error(where + ".name: duplicate class name '" + c.name + "'");
    }
  }
  return Status::Ok();
}

std::optional<std::size_t> ClassList::IndexOfId(std::uint16_t id) const {
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    if (classes_[i].id == id) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> ClassList::IndexOfName(const std::string& name) const {
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    if (classes_[i].name == name) return i;
  }
  return std::nullopt;
}

std::size_t ClassList::IdSpan() const {
  std::size_t span = 0;
  for (const ClassInfo& c : classes_) span = std::max<std::size_t>(span, c.id + 1u);
  return span;
}

bool ClassList::operator==(const ClassList& other) const {
  if (classes_.size() != other.classes_.size()) return false;
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    const ClassInfo& a = classes_[i];
    const ClassInfo& b = other.classes_[i];
    if (a.id != b.id || a.name != b.name || a.r != b.r || a.g != b.g || a.b != b.b) return false;
  }
  return true;
}

}  // namespace reefmap

#pragma once
// Enum ↔ string: one name table per enum, one conversion pair over every table.
//
// An enum that configs, command lines or reports spell as text specialises EnumNames right after
// its declaration, with a noun for messages and the table of its names:
//
//   template <>
//   struct EnumNames<FusionWeight> {
//     static constexpr const char* kWhat = "fusion weight";
//     static constexpr EnumNameEntry<FusionWeight> kTable[] = {
//         {FusionWeight::kInverseSquareDepth, "inverse_square_depth"},
//         {FusionWeight::kUnit, "unit"},
//     };
//   };
//
// EnumName(value) and ParseEnum(name, &value) are then the only conversions, and the YAML binder
// (FieldBinder::Enum) goes through the same pair. An unknown name is an error that lists every
// name of the table, so the valid choices a message offers cannot drift from the enum.

#include <string>

#include "reefmap/core/status.h"

namespace reefmap {

template <typename E>
struct EnumNameEntry {
  E value;
  const char* name;
};

// Specialised once per enum (see above); the primary template has no table.
template <typename E>
struct EnumNames;

// The name of `value`; "invalid" for a value outside the table (a cast integer).
template <typename E>
const char* EnumName(E value) {
  for (const EnumNameEntry<E>& entry : EnumNames<E>::kTable) {
    if (entry.value == value) return entry.name;
  }
  return "invalid";
}

// Every name of E in table order, separated by ", ".
template <typename E>
std::string EnumNameList() {
  std::string list;
  for (const EnumNameEntry<E>& entry : EnumNames<E>::kTable) {
    if (!list.empty()) list += ", ";
    list += entry.name;
  }
  return list;
}

// Sets *value to the enum named `name`; otherwise leaves it unchanged and returns
// "unknown <what> '<name>' (valid: <every name>)".
template <typename E>
Status ParseEnum(const std::string& name, E* value) {
  for (const EnumNameEntry<E>& entry : EnumNames<E>::kTable) {
    if (name == entry.name) {
      *value = entry.value;
      return Status::Ok();
    }
  }
  return Status::Error("unknown " + std::string(EnumNames<E>::kWhat) + " '" + name +
                       "' (valid: " + EnumNameList<E>() + ")");
}

}  // namespace reefmap

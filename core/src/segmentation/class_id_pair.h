#pragma once
// Shared check of the two label ids a binary segmentation writes (private to core/segmentation).

#include <cstdint>
#include <string>

#include "reefmap/core/class_list.h"
#include "reefmap/core/status.h"

namespace reefmap {

inline Status ValidateClassIdPair(std::uint16_t object_class_id, std::uint16_t background_class_id) {
  if (object_class_id == kUnknownClassId || background_class_id == kUnknownClassId) {
    return Status::Error("object_class_id/background_class_id: " +
                         std::to_string(kUnknownClassId) + " is reserved for unknown pixels");
  }
  if (object_class_id == background_class_id) {
    return Status::Error("background_class_id: must differ from object_class_id (" +
                         std::to_string(object_class_id) + ")");
  }
  return Status::Ok();
}

}  // namespace reefmap

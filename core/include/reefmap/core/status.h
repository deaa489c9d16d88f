#pragma once
// Error reporting shared by every module.
//
// Errors a user can cause (a bad file, config or frame) are reported with a message that names
// the culprit: as a Status from Options::Validate(), or as an InputError thrown by readers and
// writers. Assertions are reserved for programmer errors.

#include <stdexcept>
#include <string>
#include <utility>

namespace reefmap {

// Thrown for user-caused errors; what() names the file, field, line or frame at fault.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Outcome of a validation: ok, or an error message naming the offending field.
class Status {
 public:
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return message_.empty(); }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return ok(); }

  // Prefixes the message with a context such as "superpixel." so nested Options report
  // the full path of the field.
  Status WithContext(const std::string& context) const {
    return ok() ? *this : Status(context + message_);
  }
  // Throws InputError when not ok.
  void ThrowIfError() const {
    if (!ok()) throw InputError(message_);
  }

 private:
  Status() = default;
  explicit Status(std::string message) : message_(message.empty() ? "error" : std::move(message)) {}
  std::string message_;
};

}  // namespace reefmap

// Returns the Status of `expr` from the enclosing function when it is an error.
#define REEFMAP_RETURN_IF_ERROR(expr)           \
  do {                                          \
    const ::reefmap::Status _status = (expr);   \
    if (!_status.ok()) return _status;          \
  } while (0)

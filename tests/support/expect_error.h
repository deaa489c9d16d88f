#pragma once
// Expects a call to throw reefmap::InputError whose message contains every fragment, and prints
// the whole message when it does not.

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "reefmap/core/status.h"

namespace reefmap::testing {

template <typename Fn>
void ExpectInputError(Fn&& fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "expected reefmap::InputError, nothing was thrown";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& f : fragments) {
      EXPECT_NE(message.find(f), std::string::npos)
          << "expected the message to contain '" << f << "'\n  actual message: " << message;
    }
  }
}

// Non-overlapping occurrences of `fragment` in `text` (e.g. a note that must appear once).
inline std::size_t CountOccurrences(const std::string& text, const std::string& fragment) {
  std::size_t n = 0;
  for (auto at = text.find(fragment); at != std::string::npos;
       at = text.find(fragment, at + fragment.size())) {
    ++n;
  }
  return n;
}

inline void ExpectContains(const std::string& text, const std::string& fragment) {
  EXPECT_NE(text.find(fragment), std::string::npos)
      << "expected to find '" << fragment << "'\n  in: " << text;
}

}  // namespace reefmap::testing

// The image size limit: the check and its message for the largest sizes a PNG header can claim.

#include <string>

#include <gtest/gtest.h>

#include "reefmap/core/resource_limits.h"

namespace reefmap {
namespace {

TEST(ResourceLimits, ImageSizeLimitAcceptsUpToTheLimitAndNamesAnyLargerProduct) {
  const long long limit = static_cast<long long>(CurrentResourceLimits().max_image_pixels);
  EXPECT_TRUE(CheckImageSizeLimit(limit, 1).ok());
  EXPECT_TRUE(CheckImageSizeLimit(1, limit).ok());
  EXPECT_FALSE(CheckImageSizeLimit(limit + 1, 1).ok());
  const Status small = CheckImageSizeLimit(5000, 4000);
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.message().find("5000x4000 = 20000000 pixels"), std::string::npos) << small.message();
  // Found by the png fuzzer: two 32-bit dimensions overflowed the product in the message
  // (signed overflow; it read "= -8589934591 pixels").
  const Status huge = CheckImageSizeLimit(4294967295LL, 4294967295LL);
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.message().find("4294967295x4294967295 = 18446744065119617024 pixels"),
            std::string::npos)
      << huge.message();
}

}  // namespace
}  // namespace reefmap

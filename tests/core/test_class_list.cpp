#include <gtest/gtest.h>

#include "reefmap/core/class_list.h"

namespace reefmap {
namespace {

TEST(ClassList, LooksUpByIdAndName) {
  const ClassList classes({{3, "sand"}, {7, "coral"}});
  EXPECT_EQ(classes.IndexOfId(7), 1u);
  EXPECT_EQ(classes.IndexOfName("sand"), 0u);
  EXPECT_FALSE(classes.IndexOfId(4).has_value());
  EXPECT_EQ(classes.IdSpan(), 8u);
  EXPECT_TRUE(classes.Validate().ok());
}

TEST(ClassList, RejectsDuplicatesAndReservedIds) {
  EXPECT_NE(ClassList({{1, "a"}, {1, "b"}}).Validate().message().find("duplicate class id"),
            std::string::npos);
  EXPECT_NE(ClassList({{1, "a"}, {2, "a"}}).Validate().message().find("duplicate class name"),
            std::string::npos);
  EXPECT_NE(ClassList({{kUnknownClassId, "x"}}).Validate().message().find("reserved"),
            std::string::npos);
  EXPECT_NE(ClassList({{1, ""}}).Validate().message().find("name"), std::string::npos);
}

}  // namespace
}  // namespace reefmap

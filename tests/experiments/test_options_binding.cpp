#include <gtest/gtest.h>

#include "reefmap/core/status.h"
#include "reefmap/experiments/options_binding.h"
#include "support/expect_error.h"

namespace reefmap {

enum class Mode { kFast, kExact };
template <>
struct EnumNames<Mode> {
  static constexpr const char* kWhat = "mode";
  static constexpr EnumNameEntry<Mode> kTable[] = {{Mode::kFast, "fast"}, {Mode::kExact, "exact"}};
};

namespace {

using testing::ExpectInputError;

struct Inner {
  double sigma_m = 0.01;
  Mode mode = Mode::kFast;
};
struct Outer {
  int iterations = 3;
  bool enabled = true;
  std::string name = "x";
  std::vector<double> thresholds = {1, 2};
  Inner inner;
};

void Bind(FieldBinder& b, Inner& o) {
  b.Field("sigma_m", o.sigma_m);
  b.Enum("mode", o.mode);
}
void Bind(FieldBinder& b, Outer& o) {
  b.Field("iterations", o.iterations);
  b.Field("enabled", o.enabled);
  b.Field("name", o.name);
  b.Field("thresholds", o.thresholds);
  b.Nested("inner", [&](FieldBinder& c) { Bind(c, o.inner); });
}
auto kBind = [](FieldBinder& b, Outer& o) { Bind(b, o); };

TEST(OptionsBinding, ReadsGivenFieldsAndKeepsDefaults) {
  Outer o;
  const YAML::Node resolved = ReadOptions(
      YAML::Load("{iterations: 7, inner: {mode: exact}, thresholds: [0.5]}"), "f.yaml", "opts.", &o, kBind);
  EXPECT_EQ(o.iterations, 7);
  EXPECT_EQ(o.inner.mode, Mode::kExact);
  EXPECT_EQ(o.inner.sigma_m, 0.01);
  EXPECT_EQ(o.thresholds, std::vector<double>{0.5});
  // The resolved block lists every field, defaults included.
  EXPECT_EQ(resolved["inner"]["sigma_m"].as<double>(), 0.01);
  EXPECT_EQ(resolved["inner"]["mode"].as<std::string>(), "exact");
  EXPECT_EQ(resolved["enabled"].as<bool>(), true);
  Outer again;
  ReadOptions(resolved, "f.yaml", "", &again, kBind);
  EXPECT_EQ(again.iterations, 7);
  EXPECT_EQ(again.inner.mode, Mode::kExact);
}

TEST(OptionsBinding, NullBlockMeansDefaults) {
  Outer o;
  ReadOptions(YAML::Node(), "f.yaml", "", &o, kBind);
  EXPECT_EQ(o.iterations, 3);
}

TEST(OptionsBinding, UnknownKeysWrongTypesAndBadEnumsAreErrors) {
  Outer o;
  ExpectInputError([&] { ReadOptions(YAML::Load("{iteration: 7}"), "f.yaml", "opts.", &o, kBind); },
                   {"f.yaml:1", "unknown key 'opts.iteration'", "iterations"});
  ExpectInputError([&] { ReadOptions(YAML::Load("{inner: {sigma: 1}}"), "f.yaml", "opts.", &o, kBind); },
                   {"unknown key 'opts.inner.sigma'"});
  ExpectInputError([&] { ReadOptions(YAML::Load("{iterations: many}"), "f.yaml", "opts.", &o, kBind); },
                   {"opts.iterations has the wrong type"});
  ExpectInputError([&] { ReadOptions(YAML::Load("{inner: {mode: slow}}"), "f.yaml", "", &o, kBind); },
                   {"f.yaml:1", "inner.mode", "unknown mode 'slow' (valid: fast, exact)"});
}

}  // namespace
}  // namespace reefmap

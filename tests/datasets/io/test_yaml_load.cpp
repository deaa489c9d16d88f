// Strict YAML loading (yaml_load.h): one document, no duplicate keys, a bounded number of nodes
// once aliases are expanded, malformed files named with line and column.

#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// Reference: nodes of a parsed document counted by walking it, aliases walked every time they
// occur (the expansion the streaming count computes without walking).
std::size_t WalkCount(const YAML::Node& n) {
  std::size_t count = 1;
  if (n.IsMap()) {
    for (const auto& kv : n) count += WalkCount(kv.first) + WalkCount(kv.second);
  } else if (n.IsSequence()) {
    for (const auto& item : n) count += WalkCount(item);
  }
  return count;
}

// `levels` anchors, each a list of `fan` aliases of the one before, the first of `fan` scalars.
std::string AliasTower(int levels, int fan, const std::string& tail) {
  std::string text = "defs:\n  l0: &l0 [";
  for (int i = 0; i < fan; ++i) text += std::string(i ? ", " : "") + "x";
  text += "]\n";
  for (int l = 1; l < levels; ++l) {
    text += "  l" + std::to_string(l) + ": &l" + std::to_string(l) + " [";
    for (int i = 0; i < fan; ++i) text += std::string(i ? ", " : "") + "*l" + std::to_string(l - 1);
    text += "]\n";
  }
  return text + tail;
}

TEST(YamlLoad, ExpandedCountMatchesAWalkOfTheDocument) {
  for (const std::string& text :
       {std::string("a: 1\nb: [1, 2, {c: 3}]\n"), AliasTower(3, 3, "use: *l2\n"),
        AliasTower(4, 2, "use: {x: *l3, y: *l1}\n"),
        std::string("base: &b {p: 1, q: [1, 2]}\nm: {<<: *b, r: 3}\nn: *b\n")}) {
    SCOPED_TRACE(text);
    EXPECT_EQ(ExpandedYamlNodeCount(text, 1u << 30), WalkCount(YAML::Load(text)));
  }
}

TEST(YamlLoad, AnAliasBombIsRefusedNamingTheLineAndTheLimit) {
  TempDir dir;
  // Ten levels of ten aliases: 10^10 nodes to anything that walks them.
  WriteTextFile(dir / "bomb.yaml", AliasTower(10, 10, "options: {x: *l9}\n"));
  ExpectInputError([&] { LoadYamlFileStrict(dir / "bomb.yaml"); },
                   {"bomb.yaml:", "max_yaml_nodes", "--limit max_yaml_nodes"});
  // Below the limit the same structure loads.
  WriteTextFile(dir / "small.yaml", AliasTower(3, 10, "options: {x: *l2}\n"));
  EXPECT_TRUE(LoadYamlFileStrict(dir / "small.yaml")["options"]["x"].IsSequence());
  ResourceLimits limits;
  limits.max_yaml_nodes = 500;
  SetResourceLimits(limits);
  ExpectInputError([&] { LoadYamlFileStrict(dir / "small.yaml"); }, {"more than 500"});
  SetResourceLimits(ResourceLimits{});
}

TEST(YamlLoad, DuplicateKeysAndSecondDocumentsAreErrors) {
  TempDir dir;
  WriteTextFile(dir / "dup.yaml", "a: 1\nb:\n  c: 2\n  d: 3\n  c: 4\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "dup.yaml"); },
                   {"dup.yaml:5", "duplicate key 'c'", "first on line 3"});
  WriteTextFile(dir / "flow.yaml", "{x: 1, y: 2, x: 3}\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "flow.yaml"); }, {"duplicate key 'x'"});
  // The same key in two different mappings is fine.
  WriteTextFile(dir / "ok.yaml", "a: {k: 1}\nb: {k: 2}\n");
  EXPECT_EQ(LoadYamlFileStrict(dir / "ok.yaml")["b"]["k"].as<int>(), 2);
  WriteTextFile(dir / "two.yaml", "a: 1\n---\nb: 2\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "two.yaml"); }, {"two.yaml:", "second YAML document"});
  WriteTextFile(dir / "bad.yaml", "a: [1, 2\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "bad.yaml"); }, {"bad.yaml:", "malformed YAML"});
  ExpectInputError([&] { LoadYamlFileStrict(dir / "missing.yaml"); }, {"missing.yaml", "not found"});
}

// Found by the experiment_yaml fuzzer: a list as a mapping key reached the config reader as an
// uncaught yaml-cpp conversion error instead of a message naming the line.
TEST(YamlLoad, AListOrMappingAsAKeyIsAnErrorNamingItsLine) {
  TempDir dir;
  WriteTextFile(dir / "list_key.yaml", "experiment: e\nmethods:\n ? - {name: v, mapper: voxel}\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "list_key.yaml"); },
                   {"list_key.yaml:3", "a key must be a single value"});
  WriteTextFile(dir / "map_key.yaml", "a: 1\n{b: 2}: 3\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "map_key.yaml"); },
                   {"map_key.yaml:2", "a key must be a single value"});
  WriteTextFile(dir / "alias_key.yaml", "a: &m {b: 2}\n*m : 3\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "alias_key.yaml"); },
                   {"alias_key.yaml:2", "a key must be a single value"});
  // An alias of a scalar is still a fine key.
  WriteTextFile(dir / "scalar_alias.yaml", "a: &k name\n*k : 3\n");
  EXPECT_EQ(LoadYamlFileStrict(dir / "scalar_alias.yaml")["name"].as<int>(), 3);
}

// An alias inside the node its anchor names makes a node that contains itself: yaml-cpp builds
// the cycle, and every walk of it (merge-key resolution, key checks) recursed until the stack
// overflowed (found by fuzzing). The loader refuses it at the alias's line; the node count
// saturates.
TEST(YamlLoad, AliasInsideItsOwnAnchorIsRefused) {
  TempDir dir;
  WriteTextFile(dir / "list.yaml", "a: &x [1, *x]\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "list.yaml"); },
                   {"list.yaml:1", "the node would contain itself"});
  WriteTextFile(dir / "map.yaml", "a: &x\n  b: 1\n  c: *x\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "map.yaml"); },
                   {"map.yaml:3", "the node would contain itself"});
  WriteTextFile(dir / "nested.yaml", "top:\n  a: &x\n    - [2, {c: [*x]}]\n");
  ExpectInputError([&] { LoadYamlFileStrict(dir / "nested.yaml"); },
                   {"nested.yaml:3", "the node would contain itself"});
  EXPECT_GE(ExpandedYamlNodeCount("a: &x [1, *x]\n", 1000), 1000u);
  // An alias of a finished sibling is no cycle.
  WriteTextFile(dir / "sibling.yaml", "a: &x [1, 2]\nb: [*x, *x]\n");
  EXPECT_EQ(LoadYamlFileStrict(dir / "sibling.yaml")["b"][1][1].as<int>(), 2);
}

}  // namespace
}  // namespace reefmap

#pragma once
// YAML ↔ Options without hand-parsing in every place.
//
// Each Options struct gets one `Bind(FieldBinder&, XOptions&)` function (in experiments/, so that
// core/ stays free of YAML) that names its fields once. The same function then serves to read a
// YAML block into the struct (unknown keys are errors naming key and line), and to write the
// fully resolved options back out (config.resolved.yaml).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/enum_names.h"

namespace reefmap {

class FieldBinder {
 public:
  virtual ~FieldBinder() = default;
  virtual void Field(const char* name, double& value) = 0;
  virtual void Field(const char* name, float& value) = 0;
  virtual void Field(const char* name, int& value) = 0;
  virtual void Field(const char* name, std::size_t& value) = 0;  // also std::uint64_t (same type here)
  virtual void Field(const char* name, bool& value) = 0;
  virtual void Field(const char* name, std::string& value) = 0;
  virtual void Field(const char* name, std::vector<double>& value) = 0;
  // A list of lists of strings, e.g. groups of class names: [[floor, wall], [sand, rock]].
  virtual void Field(const char* name, std::vector<std::vector<std::string>>& value) = 0;
  // A nested Options block.
  virtual void Nested(const char* name, const std::function<void(FieldBinder&)>& bind) = 0;

  // An enum through its name table (reefmap/core/enum_names.h): written as its name, read back
  // through ParseEnum, so an unknown name fails naming the field and listing every valid name.
  template <typename E>
  void Enum(const char* name, E& value) {
    std::string text = EnumName(value);
    Field(name, text);
    const Status parsed = ParseEnum(text, &value);
    if (!parsed.ok()) Fail(name, parsed.message());
  }

  // Reports a bad value of field `name` (with file, line and key path where known).
  [[noreturn]] virtual void Fail(const char* name, const std::string& message) = 0;
};

// Reads `node` (a mapping, or null for "all defaults") through Bind functions.
class YamlFieldReader final : public FieldBinder {
 public:
  // `context` prefixes key names in messages, e.g. "methods[0].options.".
  YamlFieldReader(YAML::Node node, std::filesystem::path file, std::string context);
  // Throws InputError for keys that no Bind function consumed.
  void CheckAllConsumed() const;

  void Field(const char* name, double& value) override;
  void Field(const char* name, float& value) override;
  void Field(const char* name, int& value) override;
  void Field(const char* name, std::size_t& value) override;
  void Field(const char* name, bool& value) override;
  void Field(const char* name, std::string& value) override;
  void Field(const char* name, std::vector<double>& value) override;
  void Field(const char* name, std::vector<std::vector<std::string>>& value) override;
  void Nested(const char* name, const std::function<void(FieldBinder&)>& bind) override;
  [[noreturn]] void Fail(const char* name, const std::string& message) override;

 private:
  template <typename T>
  void Read(const char* name, T& value);

  YAML::Node node_;
  std::filesystem::path file_;
  std::string context_;
  std::set<std::string> consumed_;
};

// Writes every bound field into a YAML mapping.
class YamlFieldWriter final : public FieldBinder {
 public:
  YAML::Node node() const { return node_; }

  void Field(const char* name, double& value) override { node_[name] = value; }
  void Field(const char* name, float& value) override { node_[name] = value; }
  void Field(const char* name, int& value) override { node_[name] = value; }
  void Field(const char* name, std::size_t& value) override { node_[name] = value; }
  void Field(const char* name, bool& value) override { node_[name] = value; }
  void Field(const char* name, std::string& value) override { node_[name] = value; }
  void Field(const char* name, std::vector<double>& value) override { node_[name] = value; }
  void Field(const char* name, std::vector<std::vector<std::string>>& value) override {
    node_[name] = value;
  }
  void Nested(const char* name, const std::function<void(FieldBinder&)>& bind) override;
  [[noreturn]] void Fail(const char* name, const std::string& message) override;

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

// Reads `block` into `options` with `bind`, rejecting unknown keys; returns the resolved YAML.
template <typename Options, typename BindFn>
YAML::Node ReadOptions(const YAML::Node& block, const std::filesystem::path& file,
                       const std::string& context, Options* options, BindFn bind) {
  YamlFieldReader reader(block, file, context);
  bind(reader, *options);
  reader.CheckAllConsumed();
  YamlFieldWriter writer;
  bind(writer, *options);
  return writer.node();
}

}  // namespace reefmap

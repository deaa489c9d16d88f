#include "reefmap/experiments/options_binding.h"

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap {

YamlFieldReader::YamlFieldReader(YAML::Node node, std::filesystem::path file, std::string context)
    : node_(std::move(node)), file_(std::move(file)), context_(std::move(context)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(YamlWhere(file_, node_) + ": " + context_ + " must be a mapping");
  }
}

template <typename T>
void YamlFieldReader::Read(const char* name, T& value) {
  consumed_.insert(name);
  if (!node_ || !node_.IsMap()) return;
  const YAML::Node v = node_[name];
  if (!v) return;
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(YamlWhere(file_, v) + ": " + context_ + name + " has the wrong type");
  }
}

void YamlFieldReader::Field(const char* name, double& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, float& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, int& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, std::size_t& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, bool& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, std::string& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, std::vector<double>& value) { Read(name, value); }
void YamlFieldReader::Field(const char* name, std::vector<std::vector<std::string>>& value) {
  Read(name, value);
}

void YamlFieldReader::Nested(const char* name, const std::function<void(FieldBinder&)>& bind) {
  consumed_.insert(name);
  const YAML::Node child = node_ && node_.IsMap() ? node_[name] : YAML::Node();
  YamlFieldReader reader(child, file_, context_ + name + ".");
  bind(reader);
  reader.CheckAllConsumed();
}

void YamlFieldReader::Fail(const char* name, const std::string& message) {
  const YAML::Node v = node_ && node_.IsMap() ? node_[name] : YAML::Node();
  throw InputError(YamlWhere(file_, v) + ": " + context_ + name + ": " + message);
}

void YamlFieldReader::CheckAllConsumed() const {
  if (node_ && node_.IsMap()) CheckYamlKeys(node_, consumed_, file_, context_);
}

void YamlFieldWriter::Fail(const char* name, const std::string& message) {
  throw InputError(std::string(name) + ": " + message);
}

void YamlFieldWriter::Nested(const char* name, const std::function<void(FieldBinder&)>& bind) {
  YamlFieldWriter child;
  bind(child);
  node_[name] = child.node();
}

}  // namespace reefmap

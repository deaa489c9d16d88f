#pragma once
// Every mapper a config or the CLI can name, in one visible list (no static registration).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

// What every mapper is built from besides its options.
struct MapperContext {
  PinholeCamera camera;
  ClassList classes;
  std::uint64_t seed = 1;
};

// Where the options came from, for messages ("exp.yaml:12: methods[0].options.x …").
struct OptionsSource {
  std::filesystem::path file;
  std::string context;  // key path prefix, e.g. "methods[0]."
};

struct CreatedMapper {
  std::unique_ptr<Mapper> mapper;
  YAML::Node resolved;  // {options: …, semantics: …} with every field, defaults included
};

struct MapperEntry {
  std::string name;
  std::string description;
  std::function<CreatedMapper(const YAML::Node& options, const YAML::Node& semantics,
                              const OptionsSource& source, const MapperContext& context)>
      create;
};

const std::vector<MapperEntry>& MapperCatalog();

// The one-line note `reefmap map` and `reefmap run` give for a sequence that is mapped geometry
// only (fewer than two classes); empty when the sequence has classes.
std::string GeometryOnlyNote(const ClassList& classes);
std::vector<std::string> MapperNames();

// The class of interest of a binary map: its ClassList index when the resolved semantics block
// (CreatedMapper::resolved["semantics"], or the copy in a run's config.resolved.yaml) is
// binary_logodds with a binary_class_index below `num_classes`; nullopt otherwise.
std::optional<std::size_t> BinaryClassIndex(const YAML::Node& semantics, std::size_t num_classes);

// Builds mapper `name`; unknown names, unknown keys and invalid values throw InputError naming
// the file, key and line. For a sequence with fewer than two classes (HasSemanticClasses: a
// label-free TUM or ICL-NUIM recording) every mapper maps geometry only; the semantics block is
// still checked for unknown keys but not used, and resolved["semantics"] is empty.
CreatedMapper CreateMapper(const std::string& name, const YAML::Node& options,
                           const YAML::Node& semantics, const OptionsSource& source,
                           const MapperContext& context);

// The options block of mapper `name` with every field (defaults filled in) and validated, without
// building the mapper (no camera or classes needed): unknown keys, wrong types and invalid values
// throw InputError naming the file, key and line (`fallback_where`, "file:line", when the
// offending value has no line of its own).
YAML::Node ResolveMapperOptions(const std::string& name, const YAML::Node& options,
                                const OptionsSource& source, const std::string& fallback_where);

// A semantics block resolved with today's defaults for the classes a run was made with, as its
// resolved semantics `made_with` records them (num_classes, and the binary class indices its
// class_of_interest named): the block CreateMapper would resolve for that run's sequence today.
// Null when `made_with` has no num_classes (a run without classes). Throws InputError as
// CreateMapper does, and YAML::Exception when `made_with` holds a value of the wrong type (a
// hand-edited file).
YAML::Node ResolveSemanticOptions(const YAML::Node& semantics, const YAML::Node& made_with,
                                  const OptionsSource& source);

}  // namespace reefmap

#include "reefmap/datasets/io/yaml_load.h"

#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"

namespace reefmap {
namespace {

std::string Line(const YAML::Mark& mark) { return std::to_string(mark.line + 1); }

// Counts expanded nodes and checks keys and documents while the parser streams events.
class StrictHandler final : public YAML::EventHandler {
 public:
  StrictHandler(std::string name, std::size_t max_nodes, bool throw_on_limit)
      : name_(std::move(name)), max_nodes_(max_nodes), throw_on_limit_(throw_on_limit) {}

  std::size_t count() const { return count_; }
  bool over_limit() const { return over_limit_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      throw InputError(name_ + ":" + Line(mark) +
                       ": a second YAML document ('---'); reefmap reads one document per file");
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Leaf(mark, anchor, "~", true);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto size = sizes_.find(anchor);
    if (size == sizes_.end() && IsOpen(anchor)) {
      // `a: &x [*x]`: the node would contain itself, and anything that walks it never ends.
      if (throw_on_limit_) {
        throw InputError(name_ + ":" + Line(mark) +
                         ": an alias inside the node its anchor names (the node would contain "
                         "itself)");
      }
      Add(kSaturate, mark);
      return;
    }
    Add(size == sizes_.end() ? 1 : size->second, mark);
    const auto text = scalars_.find(anchor);
    Complete(mark, text == scalars_.end() ? nullptr : &text->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Leaf(mark, anchor, value, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Open_ {
    bool is_map;
    YAML::Mark mark;
    YAML::anchor_t anchor;
    std::size_t count_at_start;
    bool expecting_key = true;
    std::map<std::string, int> key_lines;  // scalar keys seen in this mapping → line
  };

  void Add(std::size_t n, const YAML::Mark& mark) {
    count_ = n > kSaturate - count_ ? kSaturate : count_ + n;
    if (count_ > max_nodes_ && !over_limit_) {
      over_limit_ = true;
      if (throw_on_limit_) {
        throw InputError(
            name_ + ":" + Line(mark) + ": more than " + std::to_string(max_nodes_) +
            " YAML nodes once aliases are expanded (limit max_yaml_nodes; raise it with "
            "--limit max_yaml_nodes=N if the file really is that large)");
      }
    }
  }

  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& text, bool null) {
    Add(1, mark);
    if (anchor != YAML::NullAnchor) {
      sizes_[anchor] = 1;
      scalars_[anchor] = text;
    }
    const std::string key = null ? std::string("~") : text;
    Complete(mark, &key);
  }

  // Whether `anchor` names a list or mapping that is still open (an ancestor of the event).
  bool IsOpen(YAML::anchor_t anchor) const {
    if (anchor == YAML::NullAnchor) return false;
    for (const Open_& open : stack_) {
      if (open.anchor == anchor) return true;
    }
    return false;
  }

  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    Add(1, mark);
    stack_.push_back({is_map, mark, anchor, count_, true, {}});
  }

  void Close() {
    Open_ done = std::move(stack_.back());
    stack_.pop_back();
    if (done.anchor != YAML::NullAnchor) sizes_[done.anchor] = 1 + (count_ - done.count_at_start);
    Complete(done.mark, nullptr);
  }

  // A node (with scalar text `key_text`, if it is a scalar) finished inside its parent.
  void Complete(const YAML::Mark& mark, const std::string* key_text) {
    if (stack_.empty() || !stack_.back().is_map) return;
    Open_& parent = stack_.back();
    if (parent.expecting_key && key_text == nullptr) {
      // A list or mapping as a key (`? [a, b]: …`, or an alias of one): reefmap's files key
      // every mapping by name, and such a key would reach the readers as a conversion error.
      throw InputError(name_ + ":" + Line(mark) +
                       ": a key must be a single value, not a list or a mapping");
    }
    if (parent.expecting_key) {
      const auto [it, inserted] = parent.key_lines.emplace(*key_text, mark.line + 1);
      if (!inserted) {
        throw InputError(name_ + ":" + Line(mark) + ": duplicate key '" + *key_text +
                         "' (first on line " + std::to_string(it->second) + ")");
      }
    }
    parent.expecting_key = !parent.expecting_key;
  }

  static constexpr std::size_t kSaturate = static_cast<std::size_t>(-1) / 2;
  std::string name_;
  std::size_t max_nodes_;
  bool throw_on_limit_;
  bool over_limit_ = false;
  std::size_t count_ = 0;
  int documents_ = 0;
  std::vector<Open_> stack_;
  std::unordered_map<YAML::anchor_t, std::size_t> sizes_;
  std::unordered_map<YAML::anchor_t, std::string> scalars_;
};

void Stream(const std::string& text, StrictHandler* handler, const std::string& name) {
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(*handler)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": malformed YAML (" + e.msg + ")");
  }
}

}  // namespace

YAML::Node ParseYamlStrict(const std::string& text, const std::string& name) {
  StrictHandler handler(name, CurrentResourceLimits().max_yaml_nodes, true);
  Stream(text, &handler, name);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": malformed YAML (" + e.msg + ")");
  }
}

YAML::Node LoadYamlFileStrict(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string() + ": file not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": read error");
  return ParseYamlStrict(text.str(), file.string());
}

std::size_t ExpandedYamlNodeCount(const std::string& text, std::size_t stop_after) {
  StrictHandler handler("<text>", stop_after, false);
  Stream(text, &handler, "<text>");
  return handler.count();
}

std::string YamlWhere(const std::filesystem::path& file, const YAML::Node& node) {
  if (!node) return file.string();
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? file.string() : file.string() + ":" + std::to_string(mark.line + 1);
}

void CheckYamlKeys(const YAML::Node& map, const std::set<std::string>& allowed,
                   const std::filesystem::path& file, const std::string& context) {
  if (!map.IsMap()) throw InputError(YamlWhere(file, map) + ": " + context + " must be a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) != 0) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw InputError(YamlWhere(file, kv.first) + ": unknown key '" + context + key + "' (known: " +
                     list + ")");
  }
}

void ThrowIfInvalid(const Status& status, const std::filesystem::path& file,
                    const YAML::Node& node, const std::string& context) {
  if (!status.ok()) throw InputError(YamlWhere(file, node) + ": " + context + status.message());
}

}  // namespace reefmap

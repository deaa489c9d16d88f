#include "reefmap/datasets/map_io/ply_reader.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/quoted_bytes.h"

namespace reefmap {
namespace {

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct TypeInfo {
  Type type;
  int size;
};

bool ParseType(const std::string& name, TypeInfo* info) {
  static const struct {
    const char* names[2];
    TypeInfo info;
  } kTypes[] = {{{"char", "int8"}, {Type::kInt8, 1}},       {{"uchar", "uint8"}, {Type::kUInt8, 1}},
                {{"short", "int16"}, {Type::kInt16, 2}},    {{"ushort", "uint16"}, {Type::kUInt16, 2}},
                {{"int", "int32"}, {Type::kInt32, 4}},      {{"uint", "uint32"}, {Type::kUInt32, 4}},
                {{"float", "float32"}, {Type::kFloat32, 4}}, {{"double", "float64"}, {Type::kFloat64, 8}}};
  for (const auto& t : kTypes) {
    if (name == t.names[0] || name == t.names[1]) {
      *info = t.info;
      return true;
    }
  }
  return false;
}

// The value of a scalar of `info` stored at p in the given byte order.
double Decode(const unsigned char* p, const TypeInfo& info, bool big_endian) {
  std::uint64_t v = 0;
  for (int i = 0; i < info.size; ++i) {
    const int byte = big_endian ? info.size - 1 - i : i;
    v |= static_cast<std::uint64_t>(p[byte]) << (8 * i);
  }
  switch (info.type) {
    case Type::kInt8: return static_cast<std::int8_t>(v);
    case Type::kUInt8: return static_cast<std::uint8_t>(v);
    case Type::kInt16: return static_cast<std::int16_t>(v);
    case Type::kUInt16: return static_cast<std::uint16_t>(v);
    case Type::kInt32: return static_cast<std::int32_t>(v);
    case Type::kUInt32: return static_cast<std::uint32_t>(v);
    case Type::kFloat32: {
      const auto u = static_cast<std::uint32_t>(v);
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    case Type::kFloat64: {
      double d;
      std::memcpy(&d, &v, 8);
      return d;
    }
  }
  return 0.0;
}

struct PropertyLayout {
  TypeInfo value;
  TypeInfo count;  // lists only
  bool list = false;
};

// Reads the body of one element from binary bytes [*at, end).
void ReadBinaryElement(const std::string& where, const std::vector<PropertyLayout>& layout,
                       bool big_endian, const unsigned char* data, std::size_t size,
                       std::size_t* at, PlyElement* element) {
  const auto fail = [&](std::size_t item) {
    throw InputError(where + ": truncated: the body ends inside element '" + element->name +
                     "' item " + std::to_string(item) + " of " + std::to_string(element->count));
  };
  for (std::size_t item = 0; item < element->count; ++item) {
    for (std::size_t k = 0; k < layout.size(); ++k) {
      const PropertyLayout& l = layout[k];
      PlyProperty& p = element->properties[k];
      if (!l.list) {
        if (*at + l.value.size > size) fail(item);
        p.values.push_back(Decode(data + *at, l.value, big_endian));
        *at += l.value.size;
        continue;
      }
      if (*at + l.count.size > size) fail(item);
      const double n = Decode(data + *at, l.count, big_endian);
      *at += l.count.size;
      if (n < 0 || *at + static_cast<std::size_t>(n) * l.value.size > size) fail(item);
      for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
        p.values.push_back(Decode(data + *at, l.value, big_endian));
        *at += l.value.size;
      }
      p.list_offsets.push_back(p.values.size());
    }
  }
}

// Reads the body of one element from ascii text starting at *at.
void ReadAsciiElement(const std::string& where, const std::vector<PropertyLayout>& layout,
                      const std::string& text, std::size_t* at, PlyElement* element) {
  std::size_t item = 0;
  const auto next = [&]() {
    while (*at < text.size() && std::isspace(static_cast<unsigned char>(text[*at]))) ++*at;
    if (*at >= text.size()) {
      throw InputError(where + ": truncated: the body ends inside element '" + element->name +
                       "' item " + std::to_string(item) + " of " + std::to_string(element->count));
    }
    const char* begin = text.c_str() + *at;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin || (end != nullptr && *end != '\0' && !std::isspace(static_cast<unsigned char>(*end)))) {
      std::size_t len = 0;
      while (begin[len] != '\0' && !std::isspace(static_cast<unsigned char>(begin[len])) && len < 32) ++len;
      throw InputError(where + ": element '" + element->name + "' item " + std::to_string(item) +
                       ": '" + std::string(begin, len) + "' is not a number");
    }
    *at += static_cast<std::size_t>(end - begin);
    return v;
  };
  for (; item < element->count; ++item) {
    for (std::size_t k = 0; k < layout.size(); ++k) {
      PlyProperty& p = element->properties[k];
      if (!layout[k].list) {
        p.values.push_back(next());
        continue;
      }
      const double n = next();
      if (n < 0 || n != static_cast<double>(static_cast<std::size_t>(n))) {
        throw InputError(where + ": element '" + element->name + "' item " + std::to_string(item) +
                         ": list length " + std::to_string(n) + " is not a count");
      }
      for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) p.values.push_back(next());
      p.list_offsets.push_back(p.values.size());
    }
  }
}

}  // namespace

const PlyProperty* PlyElement::Find(const std::string& property) const {
  for (const PlyProperty& p : properties) {
    if (p.name == property) return &p;
  }
  return nullptr;
}

const PlyElement* PlyFile::Find(const std::string& element) const {
  for (const PlyElement& e : elements) {
    if (e.name == element) return &e;
  }
  return nullptr;
}

PlyFile ReadPlyFile(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open");
  std::string line;
  int line_number = 0;
  const auto next_line = [&]() {
    if (!std::getline(in, line)) return false;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // headers written on Windows
    return true;
  };
  if (!next_line() || line != "ply") throw InputError(where + ": not a PLY file");

  PlyFile ply;
  std::vector<std::vector<PropertyLayout>> layouts;
  while (true) {
    if (!next_line()) throw InputError(where + ": the header has no end_header");
    const std::string at = where + ": header line " + std::to_string(line_number);
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word == "format") {
      ls >> ply.format;
      if (ply.format != "ascii" && ply.format != "binary_little_endian" &&
          ply.format != "binary_big_endian") {
        throw InputError(at + ": unknown format '" + QuoteBytes(ply.format) +
                         "' (ascii, binary_little_endian, binary_big_endian)");
      }
    } else if (word == "comment") {
      ply.comments.push_back(line.size() > 8 ? line.substr(8) : "");
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      if (!(ls >> e.name >> count) || count < 0) throw InputError(at + ": bad element line '" + QuoteBytes(line) + "'");
      e.count = static_cast<std::size_t>(count);
      ply.elements.push_back(std::move(e));
      layouts.emplace_back();
    } else if (word == "property") {
      if (ply.elements.empty()) throw InputError(at + ": property before any element");
      PlyProperty p;
      PropertyLayout l;
      std::string type;
      ls >> type;
      if (type == "list") {
        ls >> p.count_type >> p.type;
        l.list = true;
        if (!ParseType(p.count_type, &l.count) || l.count.type == Type::kFloat32 ||
            l.count.type == Type::kFloat64) {
          throw InputError(at + ": list length type '" + p.count_type + "' is not an integer type");
        }
      } else {
        p.type = type;
      }
      ls >> p.name;
      if (!ParseType(p.type, &l.value)) throw InputError(at + ": unknown property type in '" + QuoteBytes(line) + "'");
      if (p.name.empty()) throw InputError(at + ": property without a name");
      if (ply.elements.back().Find(p.name) != nullptr) {
        throw InputError(at + ": property '" + p.name + "' appears twice in element '" +
                         ply.elements.back().name + "'");
      }
      ply.elements.back().properties.push_back(std::move(p));
      layouts.back().push_back(l);
    } else if (word != "obj_info" && !word.empty()) {
      throw InputError(at + ": unexpected '" + QuoteBytes(word) + "'");
    }
  }
  if (ply.format.empty()) throw InputError(where + ": the header has no format line");

  const std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Counts the body cannot hold are errors before anything is allocated for them.
  std::size_t need = 0;
  for (std::size_t e = 0; e < ply.elements.size(); ++e) {
    std::size_t item_bytes = 0;
    for (const PropertyLayout& l : layouts[e]) {
      // An ascii value takes at least two characters (a digit and a separator).
      item_bytes += ply.format == "ascii" ? 2 : (l.list ? l.count.size : l.value.size);
    }
    const std::size_t count = ply.elements[e].count;
    const bool overflow = item_bytes > 0 && count > (body.size() + 1 - need) / item_bytes;
    if (overflow) {
      throw InputError(where + ": truncated: element '" + ply.elements[e].name + "' declares " +
                       std::to_string(count) + " items of at least " + std::to_string(item_bytes) +
                       " bytes, but the body has " + std::to_string(body.size()) + " bytes");
    }
    need += count * item_bytes;
    for (std::size_t k = 0; k < layouts[e].size(); ++k) {
      PlyProperty& p = ply.elements[e].properties[k];
      p.values.reserve(layouts[e][k].list ? 3 * count : count);
      if (layouts[e][k].list) {
        p.list_offsets.reserve(count + 1);
        p.list_offsets.push_back(0);
      }
    }
  }
  std::size_t at = 0;
  for (std::size_t e = 0; e < ply.elements.size(); ++e) {
    if (ply.format == "ascii") {
      ReadAsciiElement(where, layouts[e], body, &at, &ply.elements[e]);
    } else {
      ReadBinaryElement(where, layouts[e], ply.format == "binary_big_endian",
                        reinterpret_cast<const unsigned char*>(body.data()), body.size(), &at,
                        &ply.elements[e]);
    }
  }
  return ply;
}

}  // namespace reefmap

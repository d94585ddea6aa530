// PLY reader (Turk 1994; ASCII, binary_little_endian, binary_big_endian 1.0). Needs an element
// `vertex` with properties x, y, z and an element `face` with a list property `vertex_indices`
// (or `vertex_index`); any other elements and properties are skipped. Every element's declared
// count is checked against the bytes left after the header before anything is allocated: each
// binary row takes at least its fixed-size properties plus one count per list, each ASCII row at
// least two characters per property; an element with rows but no properties is refused.
#include <bit>
#include <cstring>

#include "mesh_readers.h"

namespace basso::mesh_detail {
namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };
std::optional<Type> type_from(std::string_view s) {
  if (s == "char" || s == "int8") return Type::i8;
  if (s == "uchar" || s == "uint8") return Type::u8;
  if (s == "short" || s == "int16") return Type::i16;
  if (s == "ushort" || s == "uint16") return Type::u16;
  if (s == "int" || s == "int32") return Type::i32;
  if (s == "uint" || s == "uint32") return Type::u32;
  if (s == "float" || s == "float32") return Type::f32;
  if (s == "double" || s == "float64") return Type::f64;
  return std::nullopt;
}
std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
};
struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int line = 0;
};
enum class Encoding { ascii, little, big };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after end_header's line
};

Result<Header> read_header(std::string_view b, const std::string& name) {
  Header h;
  LineReader lines(b);
  std::string_view line;
  bool format = false;
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view word = next_token(rest);
    const int at = lines.number();
    if (at == 1) {
      if (word != "ply") return mesh_error(name, "not a PLY file (no 'ply' line)", 1);
    } else if (word == "format") {
      const std::string_view enc = next_token(rest);
      if (enc == "ascii")
        h.encoding = Encoding::ascii;
      else if (enc == "binary_little_endian")
        h.encoding = Encoding::little;
      else if (enc == "binary_big_endian")
        h.encoding = Encoding::big;
      else
        return mesh_error(name, "unknown PLY format '" + std::string(enc.substr(0, 40)) + "'", at);
      format = true;
    } else if (word == "element") {
      Element e;
      e.name = std::string(next_token(rest));
      e.line = at;
      if (!parse_number(next_token(rest), e.count))
        return mesh_error(name, "element '" + e.name + "' needs a count", at);
      h.elements.push_back(std::move(e));
    } else if (word == "property") {
      if (h.elements.empty()) return mesh_error(name, "property before any element", at);
      Property p;
      std::string_view t = next_token(rest);
      if (t == "list") {
        p.list = true;
        auto ct = type_from(next_token(rest));
        if (!ct || *ct == Type::f32 || *ct == Type::f64)
          return mesh_error(name, "bad list count type", at);
        p.count_type = *ct;
        t = next_token(rest);
      }
      auto type = type_from(t);
      if (!type)
        return mesh_error(name, "unknown property type '" + std::string(t.substr(0, 40)) + "'", at);
      p.type = *type;
      p.name = std::string(next_token(rest));
      h.elements.back().properties.push_back(std::move(p));
    } else if (word == "end_header") {
      if (!format) return mesh_error(name, "PLY header without a 'format' line", at);
      h.body = lines.position();
      return h;
    }
    // Anything else (comment, obj_info, or a bare comment line such as Blender 2.47's "Created by
    // Blender3D ...") is skipped, as PLY readers commonly do.
  }
  return mesh_error(name, "truncated PLY: no 'end_header'");
}

// Checks every declared count against the bytes after the header (before any allocation).
Result<void> check_counts(const Header& h, std::size_t bytes_left, const std::string& name) {
  long double need = 0;
  for (const Element& e : h.elements) {
    // Rows of no properties take no bytes, so no file size bounds their count, and reading them
    // was a loop of up to 2^64 empty rows (found by libFuzzer: a 300-byte upload hung a worker).
    if (e.properties.empty() && e.count > 0)
      return mesh_error(name,
                        "element '" + e.name + "' declares " + std::to_string(e.count) +
                            " rows but no properties (corrupt file)",
                        e.line);
    std::size_t row = 0;
    for (const Property& p : e.properties)
      row += h.encoding == Encoding::ascii ? 2 : (p.list ? size_of(p.count_type) : size_of(p.type));
    need += static_cast<long double>(e.count) * static_cast<long double>(row);
    if (need >
        static_cast<long double>(bytes_left) + 1)  // ASCII: the last value needs no separator
      return mesh_error(name,
                        "element '" + e.name + "' declares " + std::to_string(e.count) +
                            " rows, more than the " + std::to_string(bytes_left) +
                            " bytes after the header can hold (truncated or corrupt file)",
                        e.line);
  }
  return {};
}

// Reads one value, ASCII or binary, advancing `pos`.
class Body {
 public:
  Body(std::string_view b, std::size_t pos, Encoding enc) : b_(b), pos_(pos), enc_(enc) {}
  bool read(Type t, double& out) {
    if (enc_ == Encoding::ascii) {
      while (pos_ < b_.size() && is_space(b_[pos_])) ++pos_;
      std::size_t end = pos_;
      while (end < b_.size() && !is_space(b_[end])) ++end;
      const bool ok = parse_number(b_.substr(pos_, end - pos_), out);
      pos_ = end;
      return ok;
    }
    const std::size_t n = size_of(t);
    if (pos_ + n > b_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, n);
    pos_ += n;
    if ((enc_ == Encoding::big) == (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    switch (t) {
      case Type::i8:
        out = static_cast<std::int8_t>(raw[0]);
        break;
      case Type::u8:
        out = raw[0];
        break;
      case Type::i16:
        out = load<std::int16_t>(raw);
        break;
      case Type::u16:
        out = load<std::uint16_t>(raw);
        break;
      case Type::i32:
        out = load<std::int32_t>(raw);
        break;
      case Type::u32:
        out = load<std::uint32_t>(raw);
        break;
      case Type::f32:
        out = load<float>(raw);
        break;
      case Type::f64:
        out = load<double>(raw);
        break;
    }
    return true;
  }

 private:
  template <class T>
  static T load(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }
  std::string_view b_;
  std::size_t pos_;
  Encoding enc_;
};

}  // namespace

Result<Mesh> read_ply(std::string_view b, const std::string& name, const MeshLoadOptions& options) {
  auto header = read_header(b, name);
  if (!header) return std::unexpected(header.error());
  if (auto ok = check_counts(*header, b.size() - header->body, name); !ok)
    return std::unexpected(ok.error());
  const Element* vertex_el = nullptr;
  const Element* face_el = nullptr;
  for (const Element& e : header->elements) {
    if (e.name == "vertex") vertex_el = &e;
    if (e.name == "face") face_el = &e;
  }
  if (!vertex_el || !face_el || face_el->count == 0)
    return mesh_error(name, "PLY without faces: no triangles");
  if (vertex_el->count >= 0xFFFFFFFFull) return mesh_error(name, "more than 2^32 - 1 vertices");
  if (face_el->count > options.max_triangles)
    return too_many_triangles(name, face_el->count, options);
  Mesh mesh;
  Body body(b, header->body, header->encoding);
  std::vector<std::uint32_t> polygon;
  std::vector<double> row;
  for (const Element& e : header->elements) {
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
    int slot[3] = {-1, -1, -1};
    if (is_vertex) {
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        for (int a = 0; a < 3; ++a)
          if (e.properties[k].name == std::string(1, "xyz"[a]) && !e.properties[k].list)
            slot[a] = static_cast<int>(k);
      if (slot[0] < 0 || slot[1] < 0 || slot[2] < 0)
        return mesh_error(name, "vertex element without x, y, z", e.line);
      mesh.vertices.resize(e.count);
    }
    if (is_face) mesh.triangles.reserve(e.count);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      row.assign(e.properties.size(), 0.0);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        const auto truncated = [&] {
          return mesh_error(name, "truncated or malformed PLY body: " + e.name + " " +
                                      std::to_string(i) + " of " + std::to_string(e.count) +
                                      ", property '" + p.name + "'");
        };
        if (!p.list) {
          if (!body.read(p.type, row[k])) return truncated();
          continue;
        }
        double count = 0;
        if (!body.read(p.count_type, count) || count < 0) return truncated();
        const bool indices = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (indices) polygon.clear();
        for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(count); ++j) {
          double v = 0;
          if (!body.read(p.type, v)) return truncated();
          if (!indices) continue;
          if (v < 0 || v >= static_cast<double>(vertex_el->count) || v != std::floor(v))
            return mesh_error(name, "face " + std::to_string(i) + " has vertex index " +
                                        std::to_string(static_cast<long long>(v)) +
                                        ", out of range (" + std::to_string(vertex_el->count) +
                                        " vertices)");
          polygon.push_back(static_cast<std::uint32_t>(v));
        }
        if (indices) {
          if (polygon.size() < 3)
            return mesh_error(name, "face " + std::to_string(i) + " has fewer than 3 vertices");
          if (mesh.vertices.empty()) return mesh_error(name, "faces come before the vertices");
          triangulate_polygon(mesh.vertices, polygon, mesh.triangles);
          if (mesh.triangles.size() > options.max_triangles)
            return too_many_triangles(name, mesh.triangles.size(), options);
        }
      }
      if (is_vertex) {
        Vec3f& v = mesh.vertices[i];
        for (int a = 0; a < 3; ++a)
          v[a] = static_cast<float>(row[static_cast<std::size_t>(slot[a])]);
        if (!finite(v))
          return mesh_error(name,
                            "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
      }
    }
  }
  if (mesh.triangles.empty()) return mesh_error(name, "PLY without faces: no triangles");
  return mesh;
}

}  // namespace basso::mesh_detail

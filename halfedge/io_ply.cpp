// Stanford PLY: ascii, binary_little_endian and binary_big_endian.
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "halfedge/detail/io_formats.h"
#include "halfedge/detail/text_scan.h"

namespace surf2d::detail {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::Int8;
  if (s == "uchar" || s == "uint8") return Type::UInt8;
  if (s == "short" || s == "int16") return Type::Int16;
  if (s == "ushort" || s == "uint16") return Type::UInt16;
  if (s == "int" || s == "int32") return Type::Int32;
  if (s == "uint" || s == "uint32") return Type::UInt32;
  if (s == "float" || s == "float32") return Type::Float32;
  if (s == "double" || s == "float64") return Type::Float64;
  return std::nullopt;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 1;
}

bool is_float(Type t) { return t == Type::Float32 || t == Type::Float64; }

/// What a colour value of type t is divided by: 1 for floats, 65535 for
/// ushort (16-bit colours), 255 for the other integer types (0..255, as
/// tools write them in uchar and int).
double colour_scale(Type t) {
  if (is_float(t)) return 1;
  return t == Type::UInt16 ? 65535 : 255;
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> props;
  long line = 0;
};

enum class Encoding { Ascii, Little, Big };

// Reads scalars from the body, ascii or binary, with positions for messages.
class Body {
 public:
  Body(std::string_view data, Encoding enc, long first_line, const std::string& file)
      : data_(data), enc_(enc), line_(first_line), file_(file) {}

  size_t remaining() const { return data_.size() - pos_; }

  /// `what` names the element for messages, e.g. "vertex 12 of 100".
  double scalar(Type t, const std::string& what, const std::string& prop) {
    if (enc_ == Encoding::Ascii) return ascii_scalar(t, what, prop);
    const size_t n = type_size(t);
    if (remaining() < n)
      throw ParseError(file_, 0, "truncated binary data: " + what + " is incomplete (property '" + prop +
                                     "' missing at byte " + std::to_string(pos_) + "; the file ends there)");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool swap = (enc_ == Encoding::Big) != (std::endian::native == std::endian::big);
    if (swap)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::UInt8: return b[0];
      case Type::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  /// Line of the last token (ascii), 0 for binary.
  long line() const { return enc_ == Encoding::Ascii ? token_line_ : 0; }

  void expect_end() {
    if (enc_ != Encoding::Ascii) {
      if (remaining() > 0)
        throw ParseError(file_, 0, std::to_string(remaining()) +
                                       " bytes of binary data after the last element; the header's counts are wrong");
      return;
    }
    std::string_view tok;
    if (next_token(tok)) throw ParseError(file_, token_line_, "unexpected data " + quoted(tok) + " after the last element");
  }

 private:
  bool next_token(std::string_view& tok) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) return false;
    const size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    tok = data_.substr(start, pos_ - start);
    token_line_ = line_;
    return true;
  }

  double ascii_scalar(Type t, const std::string& what, const std::string& prop) {
    std::string_view tok;
    if (!next_token(tok))
      throw ParseError(file_, line_, "the file ends inside " + what + " (property '" + prop + "' missing)");
    if (is_float(t)) {
      const auto d = parse_double(tok);
      if (!d) throw ParseError(file_, token_line_, "malformed number " + quoted(tok) + " for property '" + prop + "' of " + what);
      return *d;
    }
    const auto v = parse_integer(tok);
    if (!v) throw ParseError(file_, token_line_, "malformed integer " + quoted(tok) + " for property '" + prop + "' of " + what);
    long long lo = 0, hi = 0;
    switch (t) {
      case Type::Int8: lo = -128; hi = 127; break;
      case Type::UInt8: hi = 255; break;
      case Type::Int16: lo = -32768; hi = 32767; break;
      case Type::UInt16: hi = 65535; break;
      case Type::Int32: lo = std::numeric_limits<int32_t>::min(); hi = std::numeric_limits<int32_t>::max(); break;
      default: hi = std::numeric_limits<uint32_t>::max(); break;
    }
    if (*v < lo || *v > hi)
      throw ParseError(file_, token_line_, "integer " + quoted(tok) + " out of range for property '" + prop + "' of " + what);
    return static_cast<double>(*v);
  }

  std::string_view data_;
  Encoding enc_;
  size_t pos_ = 0;
  long line_;
  long token_line_ = 0;
  const std::string& file_;
};

}  // namespace

Mesh parse_ply(std::string_view text, const std::string& file, Warnings* warnings) {
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line) || split_tokens(line).size() != 1 || split_tokens(line)[0] != "ply")
    throw ParseError(file, 1, "not a PLY file: the first line must be 'ply'");
  std::optional<Encoding> enc;
  std::vector<Element> elements;
  bool ended = false;
  while (!ended && lines.next(line)) {
    const long ln = lines.line_number();
    const auto tok = split_tokens(line);
    if (tok.empty()) continue;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() != 3) throw ParseError(file, ln, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (tok[1] == "ascii") enc = Encoding::Ascii;
      else if (tok[1] == "binary_little_endian") enc = Encoding::Little;
      else if (tok[1] == "binary_big_endian") enc = Encoding::Big;
      else throw ParseError(file, ln, "unknown PLY format " + quoted(tok[1]));
      if (tok[2] != "1.0") throw ParseError(file, ln, "unsupported PLY version " + quoted(tok[2]) + " (expected 1.0)");
    } else if (tok[0] == "element") {
      if (tok.size() != 3) throw ParseError(file, ln, "expected 'element <name> <count>'");
      const auto count = parse_integer(tok[2]);
      if (!count || *count < 0) throw ParseError(file, ln, "malformed element count " + quoted(tok[2]));
      for (const Element& e : elements)
        if (e.name == tok[1]) throw ParseError(file, ln, "element " + quoted(tok[1]) + " is declared twice");
      elements.push_back({std::string(tok[1]), *count, {}, ln});
    } else if (tok[0] == "property") {
      if (elements.empty()) throw ParseError(file, ln, "'property' before any 'element'");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        const auto ct = parse_type(tok[2]);
        const auto it = parse_type(tok[3]);
        if (!ct || is_float(*ct)) throw ParseError(file, ln, "invalid list count type " + quoted(tok[2]));
        if (!it) throw ParseError(file, ln, "unknown property type " + quoted(tok[3]));
        p.list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = tok[4];
      } else if (tok.size() == 3) {
        const auto t = parse_type(tok[1]);
        if (!t) throw ParseError(file, ln, "unknown property type " + quoted(tok[1]));
        p.type = *t;
        p.name = tok[2];
      } else {
        throw ParseError(file, ln, "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      elements.back().props.push_back(p);
    } else if (tok[0] == "end_header") {
      ended = true;
    } else {
      throw ParseError(file, ln, "unknown PLY header line " + quoted(tok[0]));
    }
  }
  if (!ended) throw ParseError(file, lines.line_number(), "the PLY header has no 'end_header'");
  if (!enc) throw ParseError(file, lines.line_number(), "the PLY header has no 'format' line");
  const long header_end = lines.line_number();

  const Element* vertex_el = nullptr;
  const Element* face_el = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex") vertex_el = &e;
    if (e.name == "face") face_el = &e;
  }
  if (!vertex_el) throw ParseError(file, header_end, "the PLY header declares no 'vertex' element");
  if (!face_el) throw ParseError(file, header_end, "the PLY header declares no 'face' element");

  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1;
  for (size_t k = 0; k < vertex_el->props.size(); ++k) {
    const Property& p = vertex_el->props[k];
    int* slot = p.name == "x" ? &ix : p.name == "y" ? &iy : p.name == "z" ? &iz
              : p.name == "red" ? &ir : p.name == "green" ? &ig : p.name == "blue" ? &ib
              // MeshLab's names; red/green/blue win when both are present
              : p.name == "diffuse_red" && ir < 0 ? &ir : p.name == "diffuse_green" && ig < 0 ? &ig
              : p.name == "diffuse_blue" && ib < 0 ? &ib : nullptr;
    if (!slot) continue;
    if (p.list) throw ParseError(file, vertex_el->line, "vertex property '" + p.name + "' must not be a list");
    *slot = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0) throw ParseError(file, vertex_el->line, "the vertex element needs properties x and y");
  if (ir < 0 && ig < 0 && ib < 0)
    throw ParseError(file, vertex_el->line, "no vertex colours: add properties red green blue (a gradient mesh needs a colour per vertex)");
  if (ir < 0 || ig < 0 || ib < 0) throw ParseError(file, vertex_el->line, "vertex colour needs all of red, green and blue");
  int iface = -1;
  for (size_t k = 0; k < face_el->props.size(); ++k) {
    const Property& p = face_el->props[k];
    if (p.name == "vertex_indices" || p.name == "vertex_index") {
      if (!p.list || is_float(p.type))
        throw ParseError(file, face_el->line, "face property '" + p.name + "' must be a list of integers");
      iface = static_cast<int>(k);
    }
  }
  if (iface < 0) throw ParseError(file, face_el->line, "the face element needs a 'list ... vertex_indices' property");
  if (vertex_el->count > kMaxElements || face_el->count > kMaxElements)
    throw ParseError(file, (vertex_el->count > kMaxElements ? vertex_el : face_el)->line,
                     "element count exceeds surf2d's limit of " + std::to_string(kMaxElements) + " (2^30); split the mesh");

  Body body(lines.rest(), *enc, header_end + 1, file);
  Mesh mesh;
  std::vector<double> z;
  std::vector<long> vertex_lines, face_lines;
  std::vector<long long> raw;
  for (const Element& e : elements) {
    if (e.props.empty()) continue;
    // Never trust a count: each element needs at least this many bytes.
    size_t min_bytes = 0;
    for (const Property& p : e.props) min_bytes += p.list ? type_size(p.count_type) : type_size(p.type);
    if (*enc == Encoding::Ascii) min_bytes = 2 * e.props.size();  // a digit and a separator each
    const size_t slack = *enc == Encoding::Ascii ? 1 : 0;         // the last separator may be missing
    if (static_cast<unsigned long long>(e.count) > (body.remaining() + slack) / min_bytes)
      throw ParseError(file, e.line, "the header declares " + std::to_string(e.count) + " '" + e.name +
                                         "' elements but the data ends before " + e.name + " " +
                                         std::to_string((body.remaining() + slack) / min_bytes) + " (only " +
                                         std::to_string(body.remaining()) +
                                         " bytes remain); the file is truncated or the count is wrong");
    const bool is_vertex = &e == vertex_el, is_face = &e == face_el;
    if (is_vertex) {
      mesh.positions.reserve(e.count);
      mesh.colors.reserve(e.count);
    }
    std::vector<double> values(e.props.size());
    for (long long i = 0; i < e.count; ++i) {
      const std::string what = e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
      long start_line = 0;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (!p.list) {
          values[k] = body.scalar(p.type, what, p.name);
          if (k == 0) start_line = body.line();
          continue;
        }
        const double n = body.scalar(p.count_type, what, p.name + " (list count)");
        if (k == 0) start_line = body.line();
        if (n < 0 || n > kMaxFaceSize)
          throw ParseError(file, body.line(), what + ": list '" + p.name + "' claims " + std::to_string(static_cast<long long>(n)) +
                                                  " entries; surf2d reads faces of at most " + std::to_string(kMaxFaceSize) +
                                                  " (2^20) vertices");
        const size_t count = static_cast<size_t>(n);
        if (*enc != Encoding::Ascii && count * type_size(p.type) > body.remaining())
          throw ParseError(file, 0, "truncated binary data: " + what + " claims " + std::to_string(count) + " '" + p.name +
                                        "' entries but only " + std::to_string(body.remaining()) + " bytes remain");
        const bool keep = is_face && static_cast<int>(k) == iface;
        if (keep && raw.size() + count > static_cast<size_t>(kMaxElements))
          throw ParseError(file, body.line(), too_many_corners());
        for (size_t j = 0; j < count; ++j) {
          const double v = body.scalar(p.type, what, p.name);
          if (keep) raw.push_back(static_cast<long long>(v));
        }
      }
      if (is_vertex) {
        // Floats are 0..1; integers span their type (uchar 0..255, ushort 0..65535, ...).
        Color3 c{};
        const int idx[3] = {ir, ig, ib};
        for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(values[idx[k]] / colour_scale(e.props[idx[k]].type));
        mesh.add_vertex({values[ix], values[iy]}, c);
        if (iz >= 0) z.push_back(values[iz]);
        vertex_lines.push_back(start_line);
        if (!std::isfinite(values[ix]) || !std::isfinite(values[iy]))
          throw ParseError(file, start_line, what + " has a non-finite coordinate");
      }
      if (is_face) {
        mesh.face_offsets.push_back(static_cast<int>(raw.size()));
        face_lines.push_back(start_line);
      }
    }
  }
  body.expect_end();

  const long long nv = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k)
      if (raw[k] < 0 || raw[k] >= nv)
        throw ParseError(file, face_lines[f], "face " + std::to_string(f) + ": vertex index " + std::to_string(raw[k]) +
                                                  " out of range (the file has " + std::to_string(nv) + " vertices)");
  mesh.face_vertices.assign(raw.begin(), raw.end());
  if (iz >= 0) check_planar(file, z, vertex_lines, warnings, &mesh.positions);
  return mesh;
}

namespace {

template <class T>
void put(std::ostream& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.write(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace

void write_ply(const Mesh& mesh, std::ostream& out, bool binary) {
  int max_face = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) max_face = std::max(max_face, mesh.face_size(f));
  const bool small = max_face <= 255;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment surf2d gradient mesh (sRGB colours in 0..1)\n"
      << "element vertex " << mesh.num_vertices() << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "property float red\nproperty float green\nproperty float blue\n"
      << "element face " << mesh.num_faces() << "\n"
      << "property list " << (small ? "uchar" : "int") << " int vertex_indices\nend_header\n";
  if (binary) {
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      put(out, mesh.positions[v].x);
      put(out, mesh.positions[v].y);
      put(out, 0.0);
      for (float c : mesh.colors[v]) put(out, c);
    }
    for (int f = 0; f < mesh.num_faces(); ++f) {
      if (small) put(out, static_cast<uint8_t>(mesh.face_size(f)));
      else put(out, static_cast<int32_t>(mesh.face_size(f)));
      for (int v : mesh.face(f)) put(out, static_cast<int32_t>(v));
    }
    return;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Color3& c = mesh.colors[v];
    out << format_double(mesh.positions[v].x) << ' ' << format_double(mesh.positions[v].y) << " 0 "
        << format_float(c[0]) << ' ' << format_float(c[1]) << ' ' << format_float(c[2]) << '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << mesh.face_size(f);
    for (int v : mesh.face(f)) out << ' ' << v;
    out << '\n';
  }
}

}  // namespace surf2d::detail

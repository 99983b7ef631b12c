#include "gltf_io/read_off_obj_ply.h"

#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/mesh/weld.h"

namespace meshwave::io {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// Silences OpenMesh's own stream output while reading (its messages are not
// one-line errors naming the file; we report failures ourselves).
struct QuietOpenMesh {
  QuietOpenMesh() {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    omerr().enable();
    omlog().enable();
    omout().enable();
  }
};

// Builds the TriMesh through OpenMesh's own importer, as its readers do: a
// face with an invalid or repeated vertex is dropped, a non-manifold one gets
// vertices of its own, a polygon becomes a fan. (The importer reports dropped
// faces on omerr: build inside a QuietOpenMesh.)
//
// `file_vertices` receives the OpenMesh handle of every vertex the file
// lists, in the file's order (the importer's own copies for non-manifold
// faces are not in it), so the file's vertex order can be written back.
class MeshBuilder {
 public:
  MeshBuilder(OmMesh& mesh, std::vector<int>& file_vertices)
      : importer_(mesh), file_vertices_(file_vertices) {}
  // Not inlined, so that a position read as double is rounded to single
  // precision here whatever the caller: GCC 12.2's SLP vectorizer (-O2)
  // compiles the round trip double -> float -> double of two adjacent values
  // as a plain copy (once inlined into read_ply, it kept x and y of a PLY's
  // double properties unrounded, z rounded).
  [[gnu::noinline]] void vertex(float x, float y, float z) {
    file_vertices_.push_back(importer_.add_vertex(OpenMesh::Vec3f(x, y, z)).idx());
  }
  // Indices as read; one that is not a vertex index (negative, too large) makes the face invalid.
  void face(const std::vector<long long>& indices) {
    handles_.clear();
    for (long long i : indices)
      handles_.push_back(OpenMesh::VertexHandle(i >= 0 && i <= 0x7fffffff ? static_cast<int>(i) : -1));
    (void)importer_.add_face(handles_);
  }

 private:
  OpenMesh::IO::ImporterT<OmMesh> importer_;
  OpenMesh::IO::BaseImporter::VHandles handles_;
  std::vector<int>& file_vertices_;
};

// Counts an OFF header declares (for the check after reading).
struct OffLayout {
  bool binary = false;
  std::size_t vertices = 0, faces = 0;
};

// Reads an OFF file's content (comments already blanked) into `mesh`, as
// OpenMesh 9's OFF reader would, but refusing every vertex or face the file
// does not hold instead of reading past its end: OpenMesh reserves memory for
// the declared counts up front, pushes as many indices as a face's vertex
// count says even past the end of the file, and keeps its header options from
// one file to the next (a binary OFF read before made it read the next text
// as binary), so a file of a few bytes could make it allocate gigabytes.
// Header: [ST][C][N]OFF, "BINARY" one character after OFF for a binary file
// (4OFF and nOFF, other dimensions, are refused as OpenMesh refuses them).
// ASCII: the counts after the first line (vertices, faces, edges), each
// vertex 3 numbers (+3 for a normal, N) and the rest of its line (colours,
// texture coordinates: ignored), each face a vertex count and that many
// indices (+ the rest of its line with C). Binary: the same as little-endian
// 32-bit values (OpenMesh reads them in the machine's byte order), a vertex 12
// bytes (+12 for N, +12 for colours, +8 for ST), no face colours. Throws
// InputError naming the file and the first element missing or malformed.
OffLayout read_off(const std::string& content, const std::string& file, OmMesh& mesh,
                   std::vector<int>& file_vertices) {
  const std::size_t header_end = std::min(content.find('\n'), content.size());
  const std::string_view header(content.data(), header_end);
  std::size_t at = 0;
  const bool texcoords = header.substr(0, 2) == "ST";
  if (texcoords) at = 2;
  const bool colors = at < header.size() && header[at] == 'C';
  if (colors) ++at;
  const bool normals = at < header.size() && header[at] == 'N';
  if (normals) ++at;
  if (header.substr(at, 3) != "OFF")
    throw InputError(file + ": not an OFF file (the first line is not [ST][C][N]OFF [BINARY])");
  OffLayout layout;
  layout.binary = header.size() >= at + 10 && header.substr(at + 4, 6) == "BINARY";
  auto fail = [&](const std::string& what) {
    throw InputError(file + ": " + what + " (truncated or malformed OFF)");
  };
  MeshBuilder builder(mesh, file_vertices);
  std::vector<long long> indices;
  if (layout.binary) {
    std::size_t pos = header_end + 1;
    auto need = [&](std::size_t bytes, const std::string& what) {
      if (pos > content.size() || content.size() - pos < bytes) fail("the file ends before " + what);
    };
    auto u32 = [&]() {
      const auto* b = reinterpret_cast<const unsigned char*>(content.data() + pos);
      pos += 4;
      return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
             std::uint32_t(b[3]) << 24;
    };
    auto f32 = [&]() {
      const std::uint32_t bits = u32();
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    };
    need(12, "the vertex, face and edge counts");
    layout.vertices = u32();
    layout.faces = u32();
    pos += 4;
    const std::size_t record = 12 + (normals ? 12 : 0) + (colors ? 12 : 0) + (texcoords ? 8 : 0);
    if (layout.vertices > (content.size() - pos) / record)
      fail("the header declares " + std::to_string(layout.vertices) + " vertices of " +
           std::to_string(record) + " bytes, only " + std::to_string((content.size() - pos) / record) +
           " fit in the file");
    for (std::size_t v = 0; v < layout.vertices; ++v) {
      const float x = f32(), y = f32(), z = f32();
      builder.vertex(x, y, z);
      pos += record - 12;
    }
    for (std::size_t f = 0; f < layout.faces; ++f) {
      need(4, "face " + std::to_string(f) + " of " + std::to_string(layout.faces));
      const std::size_t valence = u32();
      if (valence > (content.size() - pos) / 4)
        fail("face " + std::to_string(f) + " has " + std::to_string(valence) +
             " vertices, the file ends first");
      indices.resize(valence);
      for (long long& i : indices) i = u32();
      builder.face(indices);
    }
    return layout;
  }
  std::istringstream in(content);
  std::string rest;
  std::getline(in, rest);
  unsigned int vertices = 0, faces = 0, edges = 0;
  if (!(in >> vertices >> faces >> edges)) fail("the second line is not the vertex, face and edge counts");
  layout.vertices = vertices;
  layout.faces = faces;
  float p[6];
  for (std::size_t v = 0; v < vertices; ++v) {
    for (int k = 0; k < (normals ? 6 : 3); ++k)
      if (!(in >> p[k]))
        fail("vertex " + std::to_string(v) + " of " + std::to_string(vertices) + " is not " +
             (normals ? "6 numbers (position and normal)" : "3 numbers"));
    std::getline(in, rest);
    builder.vertex(p[0], p[1], p[2]);
  }
  for (std::size_t f = 0; f < faces; ++f) {
    unsigned int valence = 0, index = 0;
    if (!(in >> valence)) fail("face " + std::to_string(f) + " of " + std::to_string(faces) + " is missing");
    indices.clear();
    for (unsigned int k = 0; k < valence; ++k) {
      if (!(in >> index))
        fail("face " + std::to_string(f) + " has " + std::to_string(valence) + " vertices, only " +
             std::to_string(k) + " indices follow");
      indices.push_back(index);
    }
    if (colors) std::getline(in, rest);
    builder.face(indices);
  }
  return layout;
}

// Blanks every `#` comment (from `#` to the end of its line) of an ASCII OFF
// file's content (OpenMesh's format has none); false when there is none.
bool blank_off_comments(std::string& content) {
  if (content.find('#') == std::string::npos) return false;
  bool in_comment = false;
  for (char& c : content) {
    if (c == '#') in_comment = true;
    if (c == '\n' || c == '\r') in_comment = false;
    if (in_comment) c = ' ';
  }
  return true;
}

// ---- PLY ----------------------------------------------------------------

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(const std::string& name, PlyType& type) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) {
      type = t;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType type) {
  switch (type) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool list = false;
  PlyType count_type = PlyType::u8;
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

// The body of a PLY file: ASCII numbers separated by whitespace, or binary
// values of either byte order. Every read is bounds-checked.
class PlyBody {
 public:
  PlyBody(const std::string& content, std::size_t pos, bool ascii, bool big_endian, const std::string& file)
      : content_(content), pos_(pos), ascii_(ascii), big_endian_(big_endian), file_(file) {}

  // One value of `type` as a double; `what` names it when it is missing or malformed.
  double value(PlyType type, const std::string& what) {
    if (ascii_) {
      while (pos_ < content_.size() && std::isspace(static_cast<unsigned char>(content_[pos_]))) ++pos_;
      const std::size_t start = pos_;
      while (pos_ < content_.size() && !std::isspace(static_cast<unsigned char>(content_[pos_]))) ++pos_;
      if (start == pos_) fail("the file ends before " + what);
      double v = 0;
      const char* first = content_.data() + start;
      if (*first == '+' && pos_ - start > 1) ++first;  // from_chars takes no '+'; PLY writers may
      const auto [end, ec] = std::from_chars(first, content_.data() + pos_, v);
      if (ec != std::errc() || end != content_.data() + pos_)
        fail(what + " '" + content_.substr(start, std::min<std::size_t>(pos_ - start, 40)) +
             "' is not a number");
      return v;
    }
    const std::size_t size = ply_size(type);
    if (content_.size() - pos_ < size) fail("the file ends before " + what);
    std::uint64_t bits = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const std::size_t byte = big_endian_ ? k : size - 1 - k;
      bits = bits << 8 | static_cast<unsigned char>(content_[pos_ + byte]);
    }
    pos_ += size;
    switch (type) {
      case PlyType::i8:
        return static_cast<std::int8_t>(bits);
      case PlyType::u8:
        return static_cast<std::uint8_t>(bits);
      case PlyType::i16:
        return static_cast<std::int16_t>(bits);
      case PlyType::u16:
        return static_cast<std::uint16_t>(bits);
      case PlyType::i32:
        return static_cast<std::int32_t>(bits);
      case PlyType::u32:
        return static_cast<std::uint32_t>(bits);
      case PlyType::f32: {
        const std::uint32_t b32 = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &b32, 4);
        return f;
      }
      case PlyType::f64: {
        double d;
        std::memcpy(&d, &bits, 8);
        return d;
      }
    }
    return 0;
  }
  // A list's length: a whole number >= 0 whose items the file can hold.
  std::size_t list_length(const PlyProperty& p, const std::string& what) {
    const double n = value(p.count_type, what + "'s length");
    if (!(n >= 0) || n != std::floor(n) || n > 1e15)
      fail(what + "'s length " + std::to_string(n) + " is not a whole number");
    const std::size_t length = static_cast<std::size_t>(n);
    // Every item takes at least one byte (ASCII: a digit or a separator).
    if (length > content_.size() - pos_)
      fail(what + " has " + std::to_string(length) + " items, the file ends first");
    return length;
  }
  std::size_t remaining() const { return content_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_ + ": " + what + " (truncated or malformed PLY)");
  }

 private:
  const std::string& content_;
  std::size_t pos_;
  bool ascii_, big_endian_;
  const std::string& file_;
};

// Reads a PLY file (ASCII, binary little- or big-endian): the vertex
// element's x, y, z and the face element's vertex_indices (or vertex_index)
// list; every other element and property is read past. Positions are kept at
// single precision, as OpenMesh's reader (used before) kept them. The header
// is checked line by line and every element the header declares must be in
// the file: OpenMesh 9's reader looped forever on a header without
// end_header, took a property before any element, reserved memory for
// whatever counts the header declared and read list lengths past the end of
// the file. Throws InputError naming the file, the element and the property.
void read_ply(const std::string& content, const std::string& file, OmMesh& mesh,
              std::vector<int>& file_vertices) {
  auto fail = [&](const std::string& what) {
    throw InputError(file + ": " + what + " (malformed PLY header)");
  };
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= content.size()) fail("the header has no end_header line");
    const std::size_t end = std::min(content.find('\n', pos), content.size());
    line.assign(content, pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(end + 1, content.size());
  };
  std::string line;
  next_line(line);
  if (line != "ply" && line != "PLY") fail("the first line is not 'ply'");
  bool ascii = false, big_endian = false, format = false;
  std::vector<PlyElement> elements;
  for (;;) {
    next_line(line);
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (keyword == "format") {
      if (w.size() != 2 || (w[0] != "ascii" && w[0] != "binary_little_endian" && w[0] != "binary_big_endian"))
        fail("'" + line.substr(0, 60) + "' is not format ascii|binary_little_endian|binary_big_endian 1.0");
      ascii = w[0] == "ascii";
      big_endian = w[0] == "binary_big_endian";
      format = true;
    } else if (keyword == "element") {
      if (w.size() != 2 || w[1].size() > 18 || w[1].find_first_not_of("0123456789") != std::string::npos)
        fail("'" + line.substr(0, 60) + "' is not element NAME COUNT");
      elements.push_back({w[0], static_cast<std::size_t>(std::stoull(w[1])), {}});
    } else if (keyword == "property") {
      if (elements.empty()) fail("a property before any element");
      PlyProperty p;
      const bool ok = w.size() == 4 && w[0] == "list"
                          ? (p.list = true, ply_type(w[1], p.count_type) && ply_type(w[2], p.type))
                          : w.size() == 2 && ply_type(w[0], p.type);
      if (!ok) fail("'" + line.substr(0, 60) + "' is not property TYPE NAME or property list TYPE TYPE NAME");
      p.name = w.back();
      elements.back().properties.push_back(p);
    } else {
      fail("unknown header line '" + line.substr(0, 60) + "'");
    }
  }
  if (!format) fail("no format line");
  PlyBody body(content, pos, ascii, big_endian, file);
  MeshBuilder builder(mesh, file_vertices);
  std::vector<long long> indices;
  for (const PlyElement& e : elements) {
    if (e.properties.empty()) continue;  // nothing to read, whatever the count
    const bool vertex = e.name == "vertex", face = e.name == "face";
    int x = -1, y = -1, z = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (!p.list && p.name == "x") x = int(k);
      if (!p.list && p.name == "y") y = int(k);
      if (!p.list && p.name == "z") z = int(k);
    }
    if (vertex && (x < 0 || y < 0 || z < 0)) fail("the vertex element has no x, y and z properties");
    double xyz[3] = {0, 0, 0};
    for (std::size_t i = 0; i < e.count; ++i) {
      // Every instance takes at least one byte: a count the file cannot hold is refused early.
      if (body.remaining() == 0)
        body.fail("the file ends before " + e.name + " " + std::to_string(i) + " of " +
                  std::to_string(e.count));
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        const std::string what = e.name + " " + std::to_string(i) + " property " + p.name;
        if (!p.list) {
          const double v = body.value(p.type, what);
          if (int(k) == x) xyz[0] = v;
          if (int(k) == y) xyz[1] = v;
          if (int(k) == z) xyz[2] = v;
          continue;
        }
        const std::size_t length = body.list_length(p, what);
        const bool corners = face && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (corners) indices.clear();
        for (std::size_t j = 0; j < length; ++j) {
          const double v = body.value(p.type, what);
          if (corners)
            indices.push_back(v == std::floor(v) && std::abs(v) < 1e15 ? static_cast<long long>(v) : -1);
        }
        if (corners) builder.face(indices);
      }
      if (vertex)
        builder.vertex(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2]));
    }
  }
}

// ---- OBJ ----------------------------------------------------------------

// Reads the geometry of a Wavefront OBJ file: "v x y z [w]" lines (kept at
// single precision, as OpenMesh's reader kept them) and "f" lines of vertex
// references ("i", "i/t", "i//n", "i/t/n"; 1-based, negative counts back from
// the last vertex read so far); every other line (vt, vn, o, g, s, usemtl,
// mtllib, comments...) is ignored, as meshwave does not use it. A face may
// name a vertex defined after it. A reference to no vertex (0, past the end)
// drops its face, as OpenMesh's importer drops it. Throws InputError naming the
// file and the line of a "v" that is not 3 numbers or an "f" reference that
// is not an integer (OpenMesh 9's reader aborted on some of these).
void read_obj(const std::string& content, const std::string& file, OmMesh& mesh,
              std::vector<int>& file_vertices) {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::vector<long long>> faces;
  std::size_t pos = 0, line_number = 0;
  std::string line;
  auto fail = [&](const std::string& what) {
    throw InputError(file + ": line " + std::to_string(line_number) + ": " + what + " (malformed OBJ)");
  };
  while (pos < content.size()) {
    const std::size_t end = std::min(content.find('\n', pos), content.size());
    line.assign(content, pos, end - pos);
    pos = end + 1;
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "v") {
      std::array<float, 3> p{};
      for (float& c : p)
        if (!(words >> c)) fail("a vertex 'v' without 3 numbers");
      positions.push_back(p);
    } else if (keyword == "f") {
      std::vector<long long> face;
      for (std::string ref; words >> ref;) {
        const std::string index = ref.substr(0, ref.find('/'));
        long long value = 0;
        const auto [last, ec] = std::from_chars(index.data(), index.data() + index.size(), value);
        if (index.empty() || ec != std::errc() || last != index.data() + index.size())
          fail("face reference '" + ref.substr(0, 40) + "' does not start with a vertex index");
        // Negative: relative to the vertices read so far; resolved here.
        face.push_back(value < 0 ? static_cast<long long>(positions.size()) + value : value - 1);
      }
      faces.push_back(std::move(face));
    }
  }
  MeshBuilder builder(mesh, file_vertices);
  for (const auto& p : positions) builder.vertex(p[0], p[1], p[2]);
  for (const auto& f : faces) builder.face(f);
}

}  // namespace

void read_off_obj_ply(Asset& asset) {
  const std::string file = asset.path.string();
  {
    std::ifstream probe(asset.path, std::ios::binary);
    if (!probe) throw IoError(file + ": cannot open for reading");
  }
  OmMesh om;
  OffLayout off;
  std::vector<int> file_vertices;  // OpenMesh handle of each vertex of the file, in its order
  {
    std::string content;
    {
      const std::vector<std::uint8_t> bytes = read_file_bytes(asset.path);
      content.assign(bytes.begin(), bytes.end());
    }
    QuietOpenMesh quiet;
    if (asset.format == AssetFormat::ply) {
      read_ply(content, file, om, file_vertices);
    } else if (asset.format == AssetFormat::obj) {
      read_obj(content, file, om, file_vertices);
    } else {
      const std::string_view first_line(content.data(), std::min(content.find('\n'), content.size()));
      if (first_line.find("BINARY") == std::string_view::npos) blank_off_comments(content);
      off = read_off(content, file, om, file_vertices);
    }
  }
  if (asset.format == AssetFormat::off && !off.binary &&
      (om.n_vertices() < off.vertices || om.n_faces() < off.faces))
    throw InputError(file + ": the OFF header declares " + std::to_string(off.vertices) + " vertices and " +
                     std::to_string(off.faces) + " faces, only " + std::to_string(om.n_vertices()) + " and " +
                     std::to_string(om.n_faces()) + " could be read (truncated or malformed)");
  LoadedMesh lm;
  lm.index = 0;
  lm.name = asset.path.stem().string();
  lm.instances.push_back(glm::dmat4(1.0));
  PrimitiveInfo info;
  info.mode = 4;
  // The primitive's vertices are the file's, in its order and number (so an
  // edit is written back vertex for vertex, gltf_io/write.h). A copy the
  // importer made for a non-manifold face is mapped back to the file vertex
  // it copied (the first file vertex at its position: welding merges
  // coincident vertices anyway).
  info.positions.resize(file_vertices.size());
  std::vector<std::uint32_t> file_of(om.n_vertices(), kUnreferencedVertex);
  std::unordered_map<glm::dvec3, std::uint32_t, ExactPositionHash> first_at;
  for (std::size_t k = 0; k < file_vertices.size(); ++k) {
    const OmMesh::Point p = om.point(OpenMesh::VertexHandle(file_vertices[k]));
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(file + ": vertex " + std::to_string(k) + " is not finite (NaN or Inf)");
    info.positions[k] = {p[0], p[1], p[2]};
    file_of[file_vertices[k]] = static_cast<std::uint32_t>(k);
    first_at.emplace(info.positions[k], static_cast<std::uint32_t>(k));
  }
  for (const auto v : om.vertices())
    if (file_of[v.idx()] == kUnreferencedVertex) {
      const OmMesh::Point p = om.point(v);
      const auto found = first_at.find(glm::dvec3(p[0], p[1], p[2]));
      assert(found != first_at.end());  // the importer copies file vertices only
      if (found != first_at.end()) file_of[v.idx()] = found->second;
    }
  for (const auto f : om.faces()) {
    glm::uvec3 t;
    int k = 0;
    bool known = true;
    for (const auto v : om.fv_range(f)) {
      if (k < 3) t[k] = file_of[v.idx()];
      known = known && file_of[v.idx()] != kUnreferencedVertex;
      ++k;
    }
    if (k == 3 && known) info.triangles.push_back(t);
  }
  info.vertex_count = info.positions.size();
  info.triangle_count = info.triangles.size();
  info.used = true;
  lm.primitives.push_back(std::move(info));
  asset.meshes.push_back(std::move(lm));
}

}  // namespace meshwave::io

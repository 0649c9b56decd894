// PLY surfaces, ascii and binary of either byte order, faces and tristrips (surface_reader.h).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"
#include "treemesh/io/ply_header.h"
#include "treemesh/io/ply_scalar.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {


using Role = detail::PlyRole;

enum class PlyKind { Other, Vertex, Face, Strips };

PlyKind kind_of(const PlyElement& e) {
  if (e.name == "vertex") return PlyKind::Vertex;
  if (e.name == "face") return PlyKind::Face;
  if (e.name == "tristrips") return PlyKind::Strips;
  return PlyKind::Other;
}

/// The shared header (ply_header.h), then ours: one vertex element with scalar x, y, z; one
/// face and/or tristrips element each with an integer 'vertex_indices' (or 'vertex_index')
/// list; a face property 'tag', 'region' or 'label' (scalar) becomes the boundary tag.
struct SurfacePlyHeader : detail::PlyHeader {
  bool tagged = false;  // the face element has a tag property
};

SurfacePlyHeader read_ply_header(const Source& src) {
  SurfacePlyHeader h;
  static_cast<detail::PlyHeader&>(h) = detail::parse_ply_header(
      src.text(), [&](std::size_t line, const std::string& m) { src.fail(line, m); });
  bool have_vertex = false, have_faces = false;
  for (std::size_t k = 0; k < h.elements.size(); ++k) {
    PlyElement& e = h.elements[k];
    const PlyKind kind = kind_of(e);
    if (kind == PlyKind::Other) continue;
    for (std::size_t o = 0; o < k; ++o)
      if (h.elements[o].name == e.name)
        src.fail(e.line, "bad PLY header: a second " + e.name + " element");
    const auto has_role = [&](Role r) {
      return std::any_of(e.props.begin(), e.props.end(),
                         [&](const PlyProperty& q) { return q.role == r; });
    };
    for (auto& p : e.props) {
      if (kind == PlyKind::Vertex && (p.name == "x" || p.name == "y" || p.name == "z")) {
        if (p.list)
          src.fail(p.line, "bad PLY header: vertex property " + in_quotes(p.name) +
                               " is a list, expected a scalar");
        p.role = Role::Coord;
        p.axis = p.name[0] - 'x';
      } else if (kind != PlyKind::Vertex &&
                 (p.name == "vertex_indices" || p.name == "vertex_index") &&
                 !has_role(Role::Indices)) {
        if (!p.list)
          src.fail(p.line, "bad PLY header: " + e.name + " property " + in_quotes(p.name) +
                               " is not a list");
        if (!ply_integral(p.type))
          src.fail(p.line, "bad PLY header: " + e.name + " property " + in_quotes(p.name) +
                               " has the non-integer item type " +
                               in_quotes(detail::ply_type_name(p.type)));
        p.role = Role::Indices;
      } else if (kind == PlyKind::Face &&
                 (p.name == "tag" || p.name == "region" || p.name == "label") &&
                 !has_role(Role::Tag) && !p.list) {
        p.role = Role::Tag;
        h.tagged = true;
      }
    }
    if (kind == PlyKind::Vertex) {
      have_vertex = true;
      bool axis[3] = {false, false, false};
      for (const auto& p : e.props)
        if (p.role == Role::Coord) axis[p.axis] = true;
      if (!axis[0] || !axis[1] || !axis[2])
        src.fail(e.line, "bad PLY header: the vertex element lacks an x, y or z property");
    } else {
      have_faces = true;
      if (!has_role(Role::Indices))
        src.fail(e.line, "bad PLY header: the " + e.name +
                             " element has no 'vertex_indices' list property");
    }
  }
  if (!have_vertex) src.fail(h.body_line, "bad PLY header: no vertex element");
  if (!have_faces)
    src.fail(h.body_line, "bad PLY header: no face (or tristrips) element: not a surface");
  return h;
}

/// The data of one element instance, as the roles need it.
struct PlyInstance {
  Vec<3> x{};
  std::vector<double> indices;
  double tag = 0;
};

std::string instance_name(const PlyElement& e, std::size_t i) {
  switch (kind_of(e)) {
    case PlyKind::Vertex:
      return "vertex " + num(i);
    case PlyKind::Face:
      return "face " + num(i);
    case PlyKind::Strips:
      return "tristrips " + num(i);
    case PlyKind::Other:
      break;
  }
  return "element " + in_quotes(e.name) + " " + num(i);
}

/// Consumes the instances and builds the faces; checks indices once all vertices are known.
class PlyBuilder {
 public:
  PlyBuilder(const Source& src, const SurfacePlyHeader& h) : src_(src), h_(h) {
    for (const auto& e : h.elements)
      if (kind_of(e) == PlyKind::Vertex) out_.vertices.reserve(src.guess(e.count, 12));
    out_.tagged = h.tagged;
  }

  /// Instance i of element e, read from `line` (0 in binary data).
  void add(const PlyElement& e, std::size_t i, const PlyInstance& in, std::size_t line) {
    switch (kind_of(e)) {
      case PlyKind::Other:
        return;
      case PlyKind::Vertex:
        if (out_.vertices.size() == kMaxVertices)
          src_.fail(line, "too many vertices (at most " + num(kMaxVertices) + ")");
        out_.vertices.push_back(in.x);
        return;
      case PlyKind::Face: {
        if (in.indices.size() < 3)
          src_.fail(line, instance_name(e, i) + " has " +
                              plural(in.indices.size(), "corner", "corners") +
                              "; a face needs at least 3");
        push_face(in.indices.data(), in.indices.size(), e, i, line);
        if (h_.tagged) {
          if (in.tag != std::floor(in.tag) || in.tag < INT_MIN || in.tag > INT_MAX)
            src_.fail(line,
                      instance_name(e, i) + ": the tag " + fmt(in.tag) + " is not an integer");
          out_.faces.tag.push_back(static_cast<int>(in.tag));
        }
        return;
      }
      case PlyKind::Strips: {
        // Triangle k of a strip s: (s[k], s[k+1], s[k+2]), odd k swapped; -1 ends a strip.
        std::size_t start = 0;
        for (std::size_t j = 0; j <= in.indices.size(); ++j) {
          if (j < in.indices.size() && in.indices[j] != -1) continue;
          for (std::size_t k = start; k + 2 < j; ++k) {
            double t[3] = {in.indices[k], in.indices[k + 1], in.indices[k + 2]};
            if ((k - start) % 2 == 1) std::swap(t[0], t[1]);
            if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // a joint
            push_face(t, 3, e, i, line);
            if (h_.tagged) out_.faces.tag.push_back(0);
          }
          start = j + 1;
        }
        return;
      }
    }
  }

  Parsed finish() {
    const std::size_t nv = out_.vertices.size();
    for (const auto& c : checks_)
      if (c.index >= nv)
        src_.fail(c.line, instance_name(*c.element, c.instance) + " references vertex " +
                              num(c.index) + ", which does not exist (" + numbering(nv, 0) + ")");
    if (out_.faces.size() == 0)
      throw InputError(src_.file() + ": no triangles: the file has " +
                       plural(nv, "vertex", "vertices") + " and no faces");
    return std::move(out_);
  }

 private:
  /// Appends the face with corners v[0..n); an index beyond the vertices read so far is checked
  /// in finish(), when all are known (a face element may come before the vertex element).
  void push_face(const double* v, std::size_t n, const PlyElement& e, std::size_t i,
                 std::size_t line) {
    std::size_t largest = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (v[k] < 0 || v[k] >= static_cast<double>(kMaxVertices))
        src_.fail(line, instance_name(e, i) + " references vertex " + fmt(v[k]) +
                            ", which does not exist (" +
                            (v[k] < 0 ? std::string("vertex indices start at 0") : "too large") +
                            ")");
      const auto index = static_cast<std::uint32_t>(v[k]);
      largest = std::max<std::size_t>(largest, index);
      out_.faces.corners.push_back(index);
    }
    out_.faces.close();
    if (largest >= out_.vertices.size()) checks_.push_back({largest, line, &e, i});
  }

  struct Check {
    std::size_t index, line;
    const PlyElement* element;
    std::size_t instance;
  };
  const Source& src_;
  const SurfacePlyHeader& h_;
  Parsed out_;
  std::vector<Check> checks_;
};

Parsed read_ply_ascii(const Source& src, const SurfacePlyHeader& h) {
  PlyBuilder b(src, h);
  LineCursor cur(src.text(), h.body_offset, h.body_line);
  string_view line;
  std::vector<string_view> tok;
  PlyInstance in;
  for (const auto& e : h.elements)
    for (std::size_t i = 0; i < e.count && !e.props.empty(); ++i) {
      const auto fail = [&](const std::string& what) {
        src.fail(cur.line(), instance_name(e, i) + ": " + what);
      };
      do {
        if (!cur.next(line))
          src.fail(cur.line(), "unexpected end of file: expected " + instance_name(e, i) +
                                   " (the header at line " + num(e.line) + " announces " +
                                   num(e.count) + " " + e.name + " elements, " + num(i) + " read)");
        split_ws(line, tok);
      } while (tok.empty());
      std::size_t t = 0;
      const auto need = [&](std::size_t n, const PlyProperty& p) {
        if (tok.size() - t < n)
          fail("too few values for the properties in the header (" + num(tok.size()) +
               " on the line, property " + in_quotes(p.name) + " is missing)");
      };
      in.indices.clear();
      for (const auto& p : e.props) {
        need(1, p);
        if (p.list) {
          const auto n = parse_int(tok[t]);
          if (!n || *n < 0)
            fail("list length " + in_quotes(tok[t]) + " of property " + in_quotes(p.name) +
                 " is not a non-negative integer");
          ++t;
          need(static_cast<std::size_t>(*n), p);
          for (long long k = 0; k < *n; ++k, ++t) {
            if (p.role != Role::Indices) continue;
            const auto v = parse_int(tok[t]);
            if (!v) fail("vertex index " + in_quotes(tok[t]) + " is not an integer");
            in.indices.push_back(static_cast<double>(*v));
          }
          continue;
        }
        if (p.role == Role::Coord) {
          in.x[p.axis] = src.coordinate(tok[t], cur.line(),
                                        instance_name(e, i) + ": " + p.name + " coordinate");
        } else {
          const auto v = parse_double(tok[t]);
          if (!v)
            fail("property " + in_quotes(p.name) + " value " + in_quotes(tok[t]) +
                 " is not a number");
          if (p.role == Role::Tag) in.tag = *v;
        }
        ++t;
      }
      if (t != tok.size())
        fail("too many values for the properties in the header (expected " + num(t) + ", found " +
             num(tok.size()) + ")");
      b.add(e, i, in, cur.line());
    }
  while (cur.next(line))
    if (!trim(line).empty())
      src.fail(cur.line(),
               "unexpected content after the last element (more elements than "
               "the header announces?)");
  return b.finish();
}

Parsed read_ply_binary(const Source& src, const SurfacePlyHeader& h) {
  PlyBuilder b(src, h);
  const bool big = h.format == PlyFormat::BinaryBE;
  const auto* const data = reinterpret_cast<const unsigned char*>(src.text().data());
  const std::size_t end = src.text().size();
  std::size_t pos = h.body_offset;
  PlyInstance in;
  for (const auto& e : h.elements) {
    if (e.props.empty()) continue;  // no bytes, whatever the count
    for (std::size_t i = 0; i < e.count; ++i) {
      const auto truncated = [&]() {
        src.fail(0, "truncated binary data: the file ends in " + instance_name(e, i) +
                        " (the "
                        "header at line " +
                        num(e.line) + " announces " + num(e.count) + " " + e.name +
                        " elements; byte " + num(pos) + ")");
      };
      in.indices.clear();
      for (const auto& p : e.props) {
        if (p.list) {
          const std::size_t cs = ply_size(p.count_type);
          if (end - pos < cs) truncated();
          const double n = ply_load(data + pos, p.count_type, big);
          if (n < 0)
            src.fail(0, instance_name(e, i) + ": negative list length " + fmt(n) + " in property " +
                            in_quotes(p.name) + " (byte " + num(pos) + ")");
          pos += cs;
          const std::size_t is = ply_size(p.type);
          const auto items = static_cast<std::size_t>(n);
          if ((end - pos) / is < items) truncated();
          if (p.role == Role::Indices)
            for (std::size_t k = 0; k < items; ++k)
              in.indices.push_back(ply_load(data + pos + k * is, p.type, big));
          pos += items * is;
          continue;
        }
        const std::size_t s = ply_size(p.type);
        if (end - pos < s) truncated();
        if (p.role != Role::Skip) {
          const double v = ply_load(data + pos, p.type, big);
          if (p.role == Role::Coord) {
            if (!std::isfinite(v))
              src.fail(0, instance_name(e, i) + ": " + p.name + " coordinate " + fmt(v) +
                              " is not finite (binary data, byte " + num(pos) + ")");
            in.x[p.axis] = v;
          } else {
            in.tag = v;
          }
        }
        pos += s;
      }
      b.add(e, i, in, 0);
    }
  }
  return b.finish();
}

}  // namespace

Parsed read_ply(const Source& src) {
  if (src.text().empty()) throw InputError(src.file() + ": the file is empty");
  const SurfacePlyHeader h = read_ply_header(src);
  return h.format == PlyFormat::Ascii ? read_ply_ascii(src, h) : read_ply_binary(src, h);
}

}  // namespace treemesh::io::detail

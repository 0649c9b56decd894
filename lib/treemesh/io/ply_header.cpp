// The PLY header grammar (ply_header.h).
#include "treemesh/io/ply_header.h"

#include <optional>

#include "treemesh/io/text_tokens.h"

namespace treemesh::io::detail {

PlyHeader parse_ply_header(std::string_view text, const PlyFail& fail) {
  PlyHeader h;
  LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  const auto bad = [&](const std::string& what) { fail(cur.line(), "bad PLY header: " + what); };
  if (!cur.next(line) || trim(line) != "ply") bad("the first line must be 'ply'");
  bool have_format = false, ended = false;
  while (!ended && cur.next(line)) {
    split_ws(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tok.size() != 3)
        bad("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (tok[1] == "ascii")
        h.format = PlyFormat::Ascii;
      else if (tok[1] == "binary_little_endian")
        h.format = PlyFormat::BinaryLE;
      else if (tok[1] == "binary_big_endian")
        h.format = PlyFormat::BinaryBE;
      else
        bad("unknown format " + in_quotes(tok[1]));
      if (tok[2] != "1.0") bad("unsupported PLY version " + in_quotes(tok[2]) + " (expected 1.0)");
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3) bad("expected 'element <name> <count>'");
      const auto n = parse_int(tok[2]);
      if (!n || *n < 0)
        bad("element count " + in_quotes(tok[2]) + " is not a non-negative integer");
      PlyElement e;
      e.name = std::string(tok[1]);
      e.count = static_cast<std::size_t>(*n);
      e.line = cur.line();
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) bad("a property before any element");
      PlyProperty p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) bad("expected 'property list <count type> <item type> <name>'");
        const auto ct = ply_type(tok[2]);
        const auto it = ply_type(tok[3]);
        if (!ct) bad("unknown property type " + in_quotes(tok[2]));
        if (!it) bad("unknown property type " + in_quotes(tok[3]));
        if (!ply_integral(*ct))
          bad("list count type " + in_quotes(tok[2]) + " is not an integer type");
        p.list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3) bad("expected 'property <type> <name>'");
        const auto t = ply_type(tok[1]);
        if (!t) bad("unknown property type " + in_quotes(tok[1]));
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      p.line = cur.line();
      PlyElement& e = h.elements.back();
      for (const auto& q : e.props)
        if (q.name == p.name)
          bad("element " + in_quotes(e.name) + " has two properties " + in_quotes(p.name));
      e.props.push_back(std::move(p));
    } else if (key == "end_header") {
      ended = true;
    } else {
      bad("unknown keyword " + in_quotes(key));
    }
  }
  if (!ended) bad("no end_header line");
  if (!have_format) bad("no format line");
  h.body_offset = cur.pos();
  h.body_line = cur.line();
  return h;
}

}  // namespace treemesh::io::detail

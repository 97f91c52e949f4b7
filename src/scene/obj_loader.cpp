#include "penumbra/scene/obj_loader.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace penumbra {

int LoadResult::error_count() const {
  return static_cast<int>(std::count_if(diagnostics.begin(), diagnostics.end(),
                                        [](const Diagnostic& d) { return d.severity == Severity::error; }));
}

namespace {

// ---------------------------------------------------------------------------------------------
// Lexing: logical lines (comments stripped, backslash continuations joined) split into tokens

struct Token {
  std::string_view text;
  int column = 0;
};

struct Line {
  int number = 0;
  std::vector<Token> tokens;
  std::string_view rest_after_keyword; ///< the raw text after the first token, trimmed
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_space(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_space(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// Splits text into lines. Continuation lines are joined into an owned buffer, so tokens point
/// either into the input or into that buffer, valid until the next call to next().
class LineReader {
public:
  explicit LineReader(std::string_view text) : m_text(text) {}

  bool next(Line& line) {
    while (m_pos <= m_text.size()) {
      if (m_pos == m_text.size()) {
        m_pos = m_text.size() + 1;
        return false;
      }
      int number = m_line + 1;
      std::string_view physical = read_physical();
      std::string_view content = physical;
      // Join continuation lines ("\" as the last character before the newline)
      if (ends_with_backslash(content)) {
        std::string& buf = m_joined;
        buf.clear();
        while (ends_with_backslash(content)) {
          std::string_view t = trim_cr(content);
          buf.append(t.substr(0, t.size() - 1));
          buf.push_back(' ');
          if (m_pos >= m_text.size()) {
            content = {};
            break;
          }
          content = read_physical();
        }
        buf.append(content);
        content = buf;
      }
      if (std::size_t hash = content.find('#'); hash != std::string_view::npos) content = content.substr(0, hash);
      line.number = number;
      line.tokens.clear();
      tokenize(content, line);
      if (!line.tokens.empty()) return true;
    }
    return false;
  }

private:
  static std::string_view trim_cr(std::string_view s) {
    while (!s.empty() && (s.back() == '\r' || is_space(s.back()))) s.remove_suffix(1);
    return s;
  }
  static bool ends_with_backslash(std::string_view s) {
    s = trim_cr(s);
    return !s.empty() && s.back() == '\\';
  }
  std::string_view read_physical() {
    std::size_t end = m_text.find('\n', m_pos);
    if (end == std::string_view::npos) end = m_text.size();
    std::string_view s = m_text.substr(m_pos, end - m_pos);
    m_pos = end + 1 > m_text.size() ? m_text.size() : end + 1;
    ++m_line;
    return s;
  }
  static void tokenize(std::string_view content, Line& line) {
    std::size_t i = 0;
    while (i < content.size()) {
      while (i < content.size() && (is_space(content[i]) || content[i] == '\r')) ++i;
      if (i >= content.size()) break;
      std::size_t start = i;
      while (i < content.size() && !is_space(content[i]) && content[i] != '\r') ++i;
      line.tokens.push_back({content.substr(start, i - start), static_cast<int>(start) + 1});
    }
    line.rest_after_keyword = {};
    if (!line.tokens.empty()) {
      std::size_t after = static_cast<std::size_t>(line.tokens[0].column - 1) + line.tokens[0].text.size();
      line.rest_after_keyword = trim(content.substr(after));
    }
  }

  std::string_view m_text;
  std::size_t m_pos = 0;
  int m_line = 0;
  std::string m_joined; // tokens of a joined line point here until the next call
};

std::string show(std::string_view s) {
  // Keep messages printable whatever the bytes: escape control and non-ASCII bytes
  std::string out = "'";
  std::size_t n = 0;
  for (char c : s) {
    if (++n > 40) {
      out += "...";
      break;
    }
    unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out.push_back(c);
    }
  }
  return out + "'";
}

// ---------------------------------------------------------------------------------------------
// The loader proper

struct RawVertex {
  std::optional<Point_3> point; ///< nullopt when its line had an error (already reported)
};

struct RawFace {
  std::vector<long> refs; ///< resolved 0-based OBJ vertex indices; -1 marks a bad reference
  int material = -1;      ///< index into materials; -1 none given; -2 unknown (already reported)
  int object = 0;
  FileLoc loc;
  int number = 0;
};

class Loader {
public:
  Loader(const std::string& file, const MtlResolver& mtl) : m_file(file), m_mtl(mtl) {}

  LoadResult run(std::string_view text) {
    parse_obj(text);
    build_scene();
    LoadResult r;
    // File order: the OBJ's own problems by line, then each material library's
    std::stable_sort(m_diags.begin(), m_diags.end(), [this](const Diagnostic& a, const Diagnostic& b) {
      bool a_obj = a.loc.file == m_file, b_obj = b.loc.file == m_file;
      if (a_obj != b_obj) return a_obj;
      if (a.loc.file != b.loc.file) return a.loc.file < b.loc.file;
      return a.loc.line < b.loc.line;
    });
    r.diagnostics = m_diags;
    if (r.error_count() == 0) {
      for (const Diagnostic& d : m_diags) m_scene.warnings.push_back(d);
      r.scene = std::move(m_scene);
    }
    return r;
  }

private:
  // Reporting
  void error(const FileLoc& loc, const char* code, std::string msg) {
    m_diags.push_back({Severity::error, code, loc, std::move(msg)});
  }
  void warning(const FileLoc& loc, const char* code, std::string msg) {
    m_diags.push_back({Severity::warning, code, loc, std::move(msg)});
  }
  FileLoc at(const std::string& file, const Line& line, int column = 1) const { return {file, line.number, column}; }

  /// Parse one coordinate or colour value; reports and returns nullopt on any problem.
  std::optional<Rational> number(const std::string& file, const Line& line, const Token& t, const char* what) {
    DecimalParse p = parse_decimal(t.text);
    FileLoc loc = at(file, line, t.column);
    switch (p.status) {
    case DecimalStatus::ok: break;
    case DecimalStatus::not_a_number:
      error(loc, "nan_value", std::string(what) + " is NaN (" + show(t.text) + ")");
      return std::nullopt;
    case DecimalStatus::infinite:
      error(loc, "infinite_value", std::string(what) + " is infinite (" + show(t.text) + ")");
      return std::nullopt;
    case DecimalStatus::syntax:
      error(loc, "syntax", std::string(what) + " " + show(t.text) + " is not a decimal number: " + p.message);
      return std::nullopt;
    case DecimalStatus::too_large:
    case DecimalStatus::too_small:
      error(loc, "out_of_range", std::string(what) + " " + show(t.text) + " is beyond the range of a double");
      return std::nullopt;
    }
    if (!fits_double(p.value)) {
      error(loc, "out_of_range",
            std::string(what) + " " + show(t.text) + " is beyond the range of a double (values are evaluated in " +
                "double later; magnitudes must lie in [2.2250738585072014e-308, 1.7976931348623157e308] or be 0)");
      return std::nullopt;
    }
    return p.value;
  }

  // --- OBJ statements ------------------------------------------------------------------------

  void parse_obj(std::string_view text) {
    m_scene.path = m_file;
    LineReader reader(text);
    Line line;
    while (reader.next(line)) {
      std::string_view kw = line.tokens[0].text;
      if (kw == "v") vertex(line);
      else if (kw == "f" || kw == "fo") face(line);
      else if (kw == "o") object(line, true);
      else if (kw == "g") object(line, false);
      else if (kw == "usemtl") usemtl(line);
      else if (kw == "mtllib") mtllib(line);
      else if (kw == "vt" || kw == "vn" || kw == "vp" || kw == "s" || kw == "mg" || kw == "maplib" ||
               kw == "usemap" || kw == "lod" || kw == "bevel" || kw == "c_interp" || kw == "d_interp" ||
               kw == "shadow_obj" || kw == "trace_obj") {
        // Texture, normal, smoothing and display statements do not affect radiosity
      } else if (kw == "l" || kw == "p") {
        warn_once(at(m_file, line), "ignored_statement",
                  "'" + std::string(kw) + "' statements (lines and points) have no area and are ignored");
      } else if (kw == "cstype" || kw == "deg" || kw == "bmat" || kw == "step" || kw == "curv" || kw == "curv2" ||
                 kw == "surf" || kw == "parm" || kw == "trim" || kw == "hole" || kw == "scrv" || kw == "sp" ||
                 kw == "end" || kw == "con" || kw == "ctech" || kw == "stech") {
        warn_once(at(m_file, line), "ignored_statement", "free-form geometry is not supported and is ignored");
      } else {
        warning(at(m_file, line), "unknown_statement", "unknown statement " + show(kw) + " ignored");
      }
    }
  }

  std::string default_object_name() const {
    std::string stem = std::filesystem::path(m_file).stem().string();
    return stem.empty() ? std::string("default") : stem;
  }

  void warn_once(const FileLoc& loc, const char* code, std::string msg) {
    if (m_warned.insert(msg).second) warning(loc, code, std::move(msg));
  }

  void vertex(const Line& line) {
    const auto& t = line.tokens;
    RawVertex rv;
    if (t.size() != 4 && t.size() != 5 && t.size() != 7) {
      error(at(m_file, line), "syntax",
            "a vertex needs 3 coordinates ('v x y z'), optionally a weight or an RGB colour; got " +
                std::to_string(t.size() - 1) + " values");
      m_vertices.push_back(rv);
      return;
    }
    std::optional<Rational> c[3];
    bool ok = true;
    static const char* names[3] = {"x coordinate", "y coordinate", "z coordinate"};
    for (int i = 0; i < 3; ++i) {
      c[i] = number(m_file, line, t[static_cast<std::size_t>(i) + 1], names[i]);
      ok = ok && c[i].has_value();
    }
    if (t.size() == 5 && ok) {
      // Homogeneous weight: divide exactly
      std::optional<Rational> w = number(m_file, line, t[4], "vertex weight");
      if (!w) ok = false;
      else if (sgn(*w) == 0) {
        error(at(m_file, line, t[4].column), "syntax", "vertex weight is 0");
        ok = false;
      } else {
        for (auto& ci : c) {
          *ci /= *w;
          if (!fits_double(*ci)) {
            error(at(m_file, line, t[4].column), "out_of_range", "coordinate divided by the weight is beyond the range of a double");
            ok = false;
            break;
          }
        }
      }
    }
    if (t.size() == 7) warn_once(at(m_file, line), "ignored_statement", "vertex colours are ignored");
    if (ok) rv.point = Point_3{*c[0], *c[1], *c[2]};
    m_vertices.push_back(std::move(rv));
  }

  void face(const Line& line) {
    RawFace f;
    f.loc = at(m_file, line);
    f.material = m_current_material;
    f.object = m_current_object >= 0 ? m_current_object : default_object();
    f.number = m_face_count++;
    if (f.material == -1) {
      if (!m_warned_no_material) {
        warning(f.loc, "no_material", "faces before any 'usemtl' get the default material (white, reflectance 0.5)");
        m_warned_no_material = true;
      }
      f.material = default_material();
    }
    for (std::size_t i = 1; i < line.tokens.size(); ++i) {
      const Token& tok = line.tokens[i];
      std::string_view ref = tok.text.substr(0, tok.text.find('/'));
      f.refs.push_back(resolve_index(line, tok, ref));
    }
    m_faces.push_back(std::move(f));
  }

  long resolve_index(const Line& line, const Token& tok, std::string_view ref) {
    FileLoc loc = at(m_file, line, tok.column);
    bool negative = !ref.empty() && ref[0] == '-';
    std::string_view digits = negative ? ref.substr(1) : ref;
    if (digits.empty() ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      error(loc, "syntax", "vertex reference " + show(tok.text) + " is not an integer index");
      return -1;
    }
    if (digits.size() > 18) { // a well-formed index beyond any vertex count this reader accepts
      error(loc, "index_out_of_range",
            "vertex index " + std::string(ref) + " is out of range: " + std::to_string(m_vertices.size()) +
                " vertices are defined before this line");
      return -1;
    }
    long value = std::stol(std::string(digits));
    long count = static_cast<long>(m_vertices.size());
    long index = negative ? count - value : value - 1;
    if (value == 0) {
      error(loc, "index_out_of_range", "vertex index 0 is invalid (OBJ indices start at 1)");
      return -1;
    }
    if (index < 0 || index >= count) {
      error(loc, "index_out_of_range",
            "vertex index " + std::string(ref) + " is out of range: " + std::to_string(count) +
                " vertices are defined before this line");
      return -1;
    }
    return index;
  }

  void object(const Line& line, bool is_o) {
    std::string name = std::string(line.rest_after_keyword);
    if (!is_o && m_seen_o) return; // groups inside named objects are only grouping
    if (is_o) m_seen_o = true;
    if (name.empty()) name = default_object_name();
    m_current_object = object_named(name, at(m_file, line));
  }

  void usemtl(const Line& line) {
    std::string name = std::string(line.rest_after_keyword);
    if (name.empty()) {
      error(at(m_file, line), "syntax", "'usemtl' needs a material name");
      m_current_material = -2;
      return;
    }
    auto it = m_material_index.find(name);
    if (it == m_material_index.end()) {
      m_pending_usemtl.push_back({name, at(m_file, line, line.tokens[1].column)});
      m_current_material = -3 - static_cast<int>(m_pending_usemtl.size() - 1); // resolved at the end
      return;
    }
    m_current_material = it->second;
  }

  void mtllib(const Line& line) {
    if (line.tokens.size() < 2) {
      error(at(m_file, line), "syntax", "'mtllib' needs a file name");
      return;
    }
    // A name with spaces is taken whole if it resolves; otherwise each token is a file
    std::vector<std::pair<std::string, int>> names;
    if (line.tokens.size() > 2 && m_mtl(std::string(line.rest_after_keyword)))
      names.push_back({std::string(line.rest_after_keyword), line.tokens[1].column});
    else
      for (std::size_t i = 1; i < line.tokens.size(); ++i)
        names.push_back({std::string(line.tokens[i].text), line.tokens[i].column});
    for (const auto& [name, column] : names) {
      if (!m_loaded_mtl.insert(name).second) continue;
      std::optional<std::string> text = m_mtl(name);
      if (!text) {
        error(at(m_file, line, column), "unreadable_file", "cannot read material library " + show(name));
        continue;
      }
      parse_mtl(*text, mtl_display_name(name));
    }
  }

  std::string mtl_display_name(const std::string& name) const {
    std::filesystem::path dir = std::filesystem::path(m_file).parent_path();
    return dir.empty() ? name : (dir / name).string();
  }

  // --- MTL statements ------------------------------------------------------------------------

  void parse_mtl(std::string_view text, const std::string& file) {
    LineReader reader(text);
    Line line;
    int current = -1;
    while (reader.next(line)) {
      std::string_view kw = line.tokens[0].text;
      if (kw == "newmtl") {
        std::string name = std::string(line.rest_after_keyword);
        if (name.empty()) {
          error(at(file, line), "syntax", "'newmtl' needs a material name");
          current = -1;
          continue;
        }
        auto [it, inserted] = m_material_index.try_emplace(name, static_cast<int>(m_scene.materials.size()));
        if (!inserted) {
          const FileLoc& first = m_scene.materials[static_cast<std::size_t>(it->second)].loc;
          warning(at(file, line), "duplicate_material",
                  "material " + show(name) + " is defined again (first at " + first.file + ":" +
                      std::to_string(first.line) + "); this definition is ignored");
          current = -1;
          continue;
        }
        Material m;
        m.name = name;
        m.loc = at(file, line);
        m.kd = {0, 0, 0};
        m_scene.materials.push_back(m);
        current = it->second;
      } else if (kw == "Kd" || kw == "Ke") {
        if (current < 0) {
          error(at(file, line), "syntax", "'" + std::string(kw) + "' outside a 'newmtl' block");
          continue;
        }
        colour(file, line, kw == "Kd", m_scene.materials[static_cast<std::size_t>(current)]);
      }
      // Every other MTL statement (Ka, Ks, Ns, Ni, d, Tr, illum, map_*) does not affect diffuse radiosity
    }
  }

  void colour(const std::string& file, const Line& line, bool is_kd, Material& m) {
    const auto& t = line.tokens;
    const char* what = is_kd ? "reflectance Kd" : "emission Ke";
    if (t.size() >= 2 && (t[1].text == "spectral" || t[1].text == "xyz")) {
      error(at(file, line, t[1].column), "syntax", std::string(what) + " given as '" + std::string(t[1].text) +
                                                       "' is not supported; give RGB values");
      return;
    }
    if (t.size() != 2 && t.size() != 4) {
      error(at(file, line), "syntax", std::string(what) + " needs 1 or 3 values; got " + std::to_string(t.size() - 1));
      return;
    }
    Rgb value{};
    for (std::size_t i = 0; i < 3; ++i) {
      const Token& tok = t[t.size() == 2 ? 1 : i + 1];
      std::optional<Rational> q = number(file, line, tok, what);
      if (!q) return;
      FileLoc loc = at(file, line, tok.column);
      if (is_kd) {
        if (sgn(*q) < 0 || *q >= 1) {
          error(loc, "reflectance_out_of_range",
                "reflectance Kd " + show(tok.text) + " of material " + show(m.name) +
                    " must lie in [0, 1): a surface cannot reflect all the light it receives");
          return;
        }
        if (to_real(*q) >= 1.0) {
          error(loc, "reflectance_out_of_range",
                "reflectance Kd " + show(tok.text) + " of material " + show(m.name) + " rounds to 1 in double");
          return;
        }
      } else if (sgn(*q) < 0) {
        error(loc, "negative_emission", "emission Ke " + show(tok.text) + " of material " + show(m.name) + " is negative");
        return;
      }
      value[i] = to_real(*q);
    }
    (is_kd ? m.kd : m.ke) = value;
  }

  /// The object of faces before any 'o' or 'g' statement, named after the file.
  int default_object() {
    m_current_object = object_named(default_object_name(), {m_file, 0, 0});
    return m_current_object;
  }

  int object_named(const std::string& name, const FileLoc& loc) {
    auto [it, inserted] = m_object_index.try_emplace(name, static_cast<int>(m_scene.objects.size()));
    if (inserted) m_scene.objects.push_back({name, loc});
    return it->second;
  }

  int default_material() {
    if (m_default_material < 0) {
      Material m;
      m.name = "(default)";
      m.kd = {0.5, 0.5, 0.5};
      m_default_material = static_cast<int>(m_scene.materials.size());
      m_scene.materials.push_back(m);
    }
    return m_default_material;
  }

  // --- Building polygons ----------------------------------------------------------------------

  void build_scene() {
    resolve_pending_materials();
    m_scene.face_statements = m_face_count;
    std::map<Point_3, int, LessXYZ> vertex_ids;
    std::vector<int> scene_id(m_vertices.size(), -1);
    auto id_of = [&](long obj_index) {
      int& id = scene_id[static_cast<std::size_t>(obj_index)];
      if (id < 0) {
        const Point_3& p = *m_vertices[static_cast<std::size_t>(obj_index)].point;
        auto [it, inserted] = vertex_ids.try_emplace(p, static_cast<int>(m_scene.vertices.size()));
        if (inserted) m_scene.vertices.push_back(p);
        id = it->second;
      }
      return id;
    };

    std::map<std::vector<int>, int> seen_cycles; // canonical vertex cycle -> face number
    for (const RawFace& f : m_faces) {
      if (f.refs.size() < 3) {
        error(f.loc, "too_few_vertices",
              "polygon " + std::to_string(f.number) + " has " + std::to_string(f.refs.size()) +
                  " vertex references; a polygon needs at least 3");
        continue;
      }
      bool usable = std::all_of(f.refs.begin(), f.refs.end(), [&](long r) {
        return r >= 0 && m_vertices[static_cast<std::size_t>(r)].point.has_value();
      });
      if (!usable || f.material < 0) continue; // its problems were reported where they are

      // Drop consecutive repeats (by exact position), cyclically
      std::vector<int> ids;
      for (long r : f.refs) ids.push_back(id_of(r));
      std::vector<int> cycle;
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (cycle.empty() || cycle.back() != ids[i]) cycle.push_back(ids[i]);
      while (cycle.size() > 1 && cycle.front() == cycle.back()) cycle.pop_back();
      if (cycle.size() != ids.size())
        warning(f.loc, "repeated_vertex",
                "polygon " + std::to_string(f.number) + " repeats a vertex position consecutively; the repeat is dropped");
      std::size_t distinct = std::set<int>(cycle.begin(), cycle.end()).size();
      if (distinct < 3) {
        error(f.loc, "too_few_vertices",
              "polygon " + std::to_string(f.number) + " has only " + std::to_string(distinct) +
                  " distinct vertices; a polygon needs at least 3");
        continue;
      }

      // Exact duplicates of earlier faces are dropped (published scenes contain them)
      std::vector<int> key = cycle;
      std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
      auto [dup, fresh] = seen_cycles.try_emplace(key, f.number);
      if (!fresh) {
        warning(f.loc, "duplicate_face",
                "polygon " + std::to_string(f.number) + " is an exact duplicate of polygon " +
                    std::to_string(dup->second) + " and is dropped");
        continue;
      }
      add_polygon(f, cycle);
    }
    if (m_scene.polygons.empty() && m_diags.end() == std::find_if(m_diags.begin(), m_diags.end(), [](const Diagnostic& d) {
          return d.severity == Severity::error;
        })) {
      error({m_file, 0, 0}, "no_polygons", "the scene has no polygons ('f' statements)");
      return;
    }
    if (!m_scene.polygons.empty() && m_scene.emitters().empty() && !has_errors())
      error({m_file, 0, 0}, "no_emitter",
            "no polygon emits light: give at least one material a positive 'Ke' and use it on a face");
  }

  bool has_errors() const {
    return std::any_of(m_diags.begin(), m_diags.end(), [](const Diagnostic& d) { return d.severity == Severity::error; });
  }

  void resolve_pending_materials() {
    std::vector<int> resolved(m_pending_usemtl.size(), -2);
    for (std::size_t i = 0; i < m_pending_usemtl.size(); ++i) {
      const auto& [name, loc] = m_pending_usemtl[i];
      auto it = m_material_index.find(name);
      if (it != m_material_index.end()) {
        resolved[i] = it->second;
        continue;
      }
      std::string hint = m_loaded_mtl.empty() ? " (the file has no 'mtllib' statement)" : "";
      error(loc, "unknown_material", "material " + show(name) + " is not defined in any material library" + hint);
    }
    for (RawFace& f : m_faces)
      if (f.material <= -3) f.material = resolved[static_cast<std::size_t>(-3 - f.material)];
  }

  void add_polygon(const RawFace& f, const std::vector<int>& cycle) {
    std::vector<Point_3> pts;
    for (int v : cycle) pts.push_back(m_scene.vertices[static_cast<std::size_t>(v)]);
    std::string name = "polygon " + std::to_string(f.number);

    // A non-collinear triple spans the candidate plane; none means zero area
    std::size_t k = 2;
    while (k < pts.size() && collinear(pts[0], pts[1], pts[k])) ++k;
    if (k == pts.size()) {
      error(f.loc, "zero_area", name + " has zero area: all its vertices lie on one line");
      return;
    }
    bool planar = true;
    for (std::size_t m = 2; m < pts.size() && planar; ++m)
      planar = orientation(pts[0], pts[1], pts[k], pts[m]) == Sign::zero;

    if (planar) {
      Vector_3 n = cross(pts[1] - pts[0], pts[k] - pts[0]);
      int axis = dominant_axis(n);
      std::vector<Point_2> flat;
      for (const Point_3& p : pts) flat.push_back(project(p, axis, false));
      if (!is_simple(flat)) {
        error(f.loc, "self_intersecting", name + " is self-intersecting: two of its edges cross or touch");
        return;
      }
      push_polygon(f, cycle, 0);
      return;
    }

    // Not planar: split into triangles by ear clipping in the projection along the Newell normal
    Vector_3 n = newell_normal(pts);
    if (n.is_zero()) {
      error(f.loc, "self_intersecting", name + " is not planar and has no consistent orientation (it folds over itself)");
      return;
    }
    if (pts.size() > max_split_vertices) {
      error(f.loc, "non_planar", name + " is not planar and has " + std::to_string(pts.size()) +
                                     " vertices; penumbra splits non-planar polygons of at most " +
                                     std::to_string(max_split_vertices) + " vertices");
      return;
    }
    int axis = dominant_axis(n);
    bool flip = sgn(axis == 0 ? n.x : (axis == 1 ? n.y : n.z)) < 0;
    std::vector<Point_2> flat;
    for (const Point_3& p : pts) flat.push_back(project(p, axis, flip));
    if (!is_simple(flat)) {
      error(f.loc, "self_intersecting", name + " is not planar and its projection onto its mean plane self-intersects");
      return;
    }
    std::optional<std::vector<std::array<int, 3>>> triangles = internal::ear_clip(flat);
    if (!triangles) {
      error(f.loc, "non_planar", name + " is not planar and could not be split into triangles");
      return;
    }
    warning(f.loc, "non_planar",
            name + " is not planar (vertex " + std::to_string(first_off_plane(pts, k)) +
                " lies off the plane of the first three); split into " + std::to_string(triangles->size()) + " triangles");
    int part = 0;
    for (const auto& tri : *triangles) {
      std::vector<int> sub = {cycle[static_cast<std::size_t>(tri[0])], cycle[static_cast<std::size_t>(tri[1])],
                              cycle[static_cast<std::size_t>(tri[2])]};
      push_polygon(f, sub, part++);
    }
  }

  static std::size_t first_off_plane(const std::vector<Point_3>& pts, std::size_t k) {
    for (std::size_t m = 2; m < pts.size(); ++m)
      if (orientation(pts[0], pts[1], pts[k], pts[m]) != Sign::zero) return m;
    return 0;
  }

  void push_polygon(const RawFace& f, const std::vector<int>& cycle, int part) {
    Polygon p;
    p.number = f.number;
    p.part = part;
    p.vertices = cycle;
    p.material = f.material;
    p.object = f.object;
    p.loc = f.loc;
    std::vector<Point_3> pts = m_scene.points_of(p);
    p.normal = newell_normal(pts);
    double twice_area_sq = to_real(dot(p.normal, p.normal));
    p.area = std::sqrt(twice_area_sq) / 2;
    if (!std::isfinite(p.area) || p.area == 0) {
      error(f.loc, "out_of_range", "polygon " + std::to_string(f.number) + "'s area is beyond the range of a double");
      return;
    }
    m_scene.polygons.push_back(std::move(p));
  }

  std::string m_file;
  const MtlResolver& m_mtl;
  Scene m_scene;
  std::vector<Diagnostic> m_diags;
  std::vector<RawVertex> m_vertices;
  std::vector<RawFace> m_faces;
  std::map<std::string, int> m_material_index;
  std::map<std::string, int> m_object_index;
  std::vector<std::pair<std::string, FileLoc>> m_pending_usemtl;
  std::set<std::string> m_loaded_mtl;
  std::set<std::string> m_warned;
  int m_current_material = -1;
  int m_current_object = -1;
  int m_default_material = -1;
  int m_face_count = 0;
  bool m_seen_o = false;
  bool m_warned_no_material = false;
};

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

} // namespace

LoadResult load_obj_text(std::string_view text, const std::string& file_name, const MtlResolver& mtl) {
  return Loader(file_name, mtl).run(text);
}

LoadResult load_obj_file(const std::filesystem::path& path) {
  std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    LoadResult r;
    r.diagnostics.push_back({Severity::error, "unreadable_file", {file, 0, 0}, "no such file"});
    return r;
  }
  std::optional<std::string> text = read_file(path);
  if (!text) {
    LoadResult r;
    std::string why = std::filesystem::is_directory(path, ec) ? "is a directory, not a scene file" : "cannot be read";
    r.diagnostics.push_back({Severity::error, "unreadable_file", {file, 0, 0}, why});
    return r;
  }
  std::filesystem::path dir = path.parent_path();
  MtlResolver resolver = [dir](const std::string& name) { return read_file(dir / name); };
  return load_obj_text(*text, file, resolver);
}

Scene load_scene(const std::filesystem::path& path) {
  LoadResult r = load_obj_file(path);
  if (!r.scene) {
    std::vector<Diagnostic> errors;
    for (const Diagnostic& d : r.diagnostics)
      if (d.severity == Severity::error) errors.push_back(d);
    throw InputError(std::move(errors));
  }
  return std::move(*r.scene);
}

} // namespace penumbra

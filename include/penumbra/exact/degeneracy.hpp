#pragma once
// Degeneracy tags (DESIGN.md sec. 4). Degeneracies are data: every degenerate configuration is
// classified by one of these, handled by an explicit rule, and counted in reports. Switch on them
// exhaustively (no default:), so a new tag cannot be ignored silently.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace penumbra {

enum class Degeneracy : std::uint8_t {
  aligned_vertices,           ///< a stabbing line through three or more collinear vertices (VVV)
  many_edges,                 ///< one line through five or more edges (E5 and beyond)
  coplanar_generators,        ///< the line lies in the plane of a face, or of two edges
  parallel_edges,             ///< generators parallel, so a family of lines degenerates
  grazing,                    ///< the line touches a face at a vertex or along an edge without entering it
  touching,                   ///< two objects share a point, an edge segment or a face region
  point_on_source_plane,      ///< a receiver point in the source's plane
  point_on_source_edge,       ///< a receiver point on a source edge's line
  coincident_discontinuities, ///< two discontinuity segments overlap or cross at a mesh vertex
};

inline constexpr std::size_t degeneracy_count = 9;

constexpr std::string_view to_string(Degeneracy d) {
  switch (d) {
  case Degeneracy::aligned_vertices: return "aligned_vertices";
  case Degeneracy::many_edges: return "many_edges";
  case Degeneracy::coplanar_generators: return "coplanar_generators";
  case Degeneracy::parallel_edges: return "parallel_edges";
  case Degeneracy::grazing: return "grazing";
  case Degeneracy::touching: return "touching";
  case Degeneracy::point_on_source_plane: return "point_on_source_plane";
  case Degeneracy::point_on_source_edge: return "point_on_source_edge";
  case Degeneracy::coincident_discontinuities: return "coincident_discontinuities";
  }
  return "?";
}

/// Count per tag, in enum order (deterministic in reports).
class DegeneracyCounts {
public:
  void add(Degeneracy d, std::uint64_t n = 1) { m_counts[static_cast<std::size_t>(d)] += n; }
  void add(const DegeneracyCounts& o) {
    for (std::size_t i = 0; i < m_counts.size(); ++i) m_counts[i] += o.m_counts[i];
  }
  std::uint64_t operator[](Degeneracy d) const { return m_counts[static_cast<std::size_t>(d)]; }
  static constexpr std::array<Degeneracy, degeneracy_count> all() {
    return {Degeneracy::aligned_vertices,      Degeneracy::many_edges,
            Degeneracy::coplanar_generators,   Degeneracy::parallel_edges,
            Degeneracy::grazing,               Degeneracy::touching,
            Degeneracy::point_on_source_plane, Degeneracy::point_on_source_edge,
            Degeneracy::coincident_discontinuities};
  }

private:
  std::array<std::uint64_t, degeneracy_count> m_counts{};
};

} // namespace penumbra

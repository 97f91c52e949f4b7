#pragma once
// The scene as the Visibility Skeleton sees it (paper sec. 2): vertices with their fans of faces,
// edges with their one or two (or more) adjacent faces, faces with their exact planes, and a BVH
// to find the faces a line may meet. Built from a Scene and its Adjacency; edges of different
// objects with the same end points are one skeleton edge (a touching contact).

#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/point.hpp"
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/skeleton/internal/exact3.hpp"

#include <array>
#include <memory>
#include <utility>
#include <ostream>
#include <vector>

namespace penumbra {

/// Faces around a vertex connected through edges at that vertex (a disk or part of one); at an
/// edge of more than two faces only an object's own two faces there are connected.
struct VertexFan {
  std::vector<int> faces; ///< polygon indices, sorted
  /// Every edge at the vertex of these faces has exactly two faces (at an edge of more faces, where
  /// objects touch along it: exactly two of the fan's object): the fan is a closed sheet around the
  /// vertex, which a line through the vertex can cross. Open fans never separate.
  bool closed = false;
  /// Closed and all faces coplanar: the sheet is a plane through the vertex.
  bool flat = false;
  /// Closed and every face plane has all the fan's edge directions on one closed side: the sheet is
  /// the boundary of a convex cone K, and inner_side[i] is the side of face i's plane holding K.
  bool convex = false;
  std::vector<int> inner_side;           ///< per face of `faces`: +1 or -1 (convex fans only)
  std::vector<Vector_3> edge_directions; ///< directions of the fan's edges away from the vertex
};

struct SkeletonVertex {
  int faces_total = 0;         ///< number of polygons with this vertex
  std::vector<int> faces;      ///< polygon indices, sorted
  std::vector<int> edges;      ///< skeleton edge indices, sorted
  std::vector<VertexFan> fans; ///< a partition of `faces`
  bool touching = false;       ///< faces of two or more objects meet here, or it lies on another object's face
};

struct SkeletonEdge {
  int v0 = 0, v1 = 0;     ///< scene vertex indices, v0 < v1
  std::vector<int> faces; ///< polygon indices, sorted (one for a boundary edge of a thin polygon)
  bool touching = false;  ///< merged from edges of two or more objects, or lying on another object's face
};

struct SkeletonFace {
  std::vector<int> vertices; ///< scene vertex indices, counter-clockwise about `normal`
  std::vector<int> edges;    ///< skeleton edge of side i (vertices[i] -> vertices[i+1])
  Vector_3 normal;           ///< exact Newell normal
  Point_3 origin;            ///< a point of the plane (its first vertex)
  int axis = 2;              ///< dominant axis of the normal: dropping it projects one-to-one
  /// Faced inward (a hollow shell's wall, SkeletonScene::hollow_objects): normal and vertex order
  /// are the polygon's reversed. Vertex i is the polygon's n-1-i; side i is its side (2n-2-i) mod n.
  bool reversed = false;
};

/// Axis-aligned double box, rounded outward (conservative).
struct LineBox {
  std::array<double, 3> lo{}, hi{};
};

class SkeletonScene {
public:
  /// Build from a valid scene and its adjacency. Cost: O(polygon vertices · log) plus O(V·F) for
  /// vertices lying in face planes.
  SkeletonScene(const Scene& scene, const Adjacency& adjacency);
  ~SkeletonScene();
  SkeletonScene(SkeletonScene&&) noexcept;
  SkeletonScene& operator=(SkeletonScene&&) noexcept;

  const Scene& scene() const { return *m_scene; }
  const Point_3& point(int v) const { return m_scene->vertices[static_cast<std::size_t>(v)]; }
  const std::vector<SkeletonVertex>& vertices() const { return m_vertices; }
  const std::vector<SkeletonEdge>& edges() const { return m_edges; }
  const std::vector<SkeletonFace>& faces() const { return m_faces; }
  /// Face f's place in an order of the faces by geometry alone (their vertex points sorted, then
  /// the normal, compared lexicographically), so that ties between faces met at one point (a line
  /// crossing an edge or a vertex several faces share) go the same way whatever the file's face
  /// order. -1 (no face) comes first.
  int face_rank(int f) const { return f < 0 ? -1 : m_face_rank[static_cast<std::size_t>(f)]; }
  /// Of faces fs, the first by face_rank; -1 when fs is empty.
  int first_face(const std::vector<int>& fs) const;
  /// Rounded copies (inexact mode only): vertex v, face f's normal and origin, in double.
  const internal::Double3& point_d(int v) const { return m_point_d[static_cast<std::size_t>(v)]; }
  const internal::Double3& normal_d(int f) const { return m_normal_d[static_cast<std::size_t>(f)]; }
  const internal::Double3& origin_d(int f) const { return m_origin_d[static_cast<std::size_t>(f)]; }
  /// Enclosures of vertex v, face f's normal and origin (the filters of the exact predicates).
  const IntervalVector_3& point_iv(int v) const { return m_point_iv[static_cast<std::size_t>(v)]; }
  const IntervalVector_3& normal_iv(int f) const { return m_normal_iv[static_cast<std::size_t>(f)]; }
  const IntervalVector_3& origin_iv(int f) const { return m_origin_iv[static_cast<std::size_t>(f)]; }
  /// Scene vertices lying exactly in the plane of face f (its own and coplanar others), sorted.
  const std::vector<int>& vertices_in_plane(int f) const { return m_in_plane[static_cast<std::size_t>(f)]; }
  /// The skeleton edge joining scene vertices a and b, or -1.
  int edge_between(int a, int b) const;

  /// Faces whose box (inflated by a margin far above the rounding of the query) the line
  /// p + t·d, t real, may meet. A superset of the faces the exact line meets, in increasing order.
  /// Precondition: d is not zero; p is within the scene's extent of the scene.
  std::vector<int> faces_near_line(const std::array<double, 3>& p, const std::array<double, 3>& d) const;
  /// The margin boxes are inflated by for faces_near_line(): 1e-7 of the extent plus 1e-12 of the
  /// largest coordinate magnitude. Reference points must be accurate well within it.
  double line_margin() const;
  /// Diagonal of the scene's bounding box (double, for margins and reference points).
  double extent() const { return m_extent; }
  std::array<double, 3> centre() const { return m_centre; }

  /// Objects the skeleton faces inward (sorted): closed convex outward objects holding another
  /// object's vertex strictly inside (a scene built inside a closed box whose backs it sees). Their
  /// faces() have the polygon's normal negated and its vertices reversed, so a line inside lands
  /// on their walls as on a room's; the Scene's polygons are unchanged (light is still one-sided).
  const std::vector<int>& hollow_objects() const { return m_hollow; }
  /// Whether scene object `object` is a closed shell: at least 4 faces, and each of its edges has
  /// exactly two of its faces.
  bool closed_object(int object) const { return m_closed[static_cast<std::size_t>(object)]; }

  /// Invariants: edges sorted and unique, every face side names its edge, fans partition faces.
  bool is_valid(std::ostream* why = nullptr) const;

private:
  struct Bvh;
  // The constructor's steps, in order
  std::vector<std::vector<int>> build_edges_and_faces(const Adjacency& adjacency);
  void find_closed();
  void find_hollow();
  void renumber_edges(std::vector<std::vector<int>>& edge_objects);
  void link_vertices();
  void build_fans();
  void build_fans_at(int v);
  void classify_closed_fan(VertexFan& fan) const;
  std::vector<int> same_object_faces(int e, int f) const; ///< edge e's faces of face f's object
  std::vector<std::pair<int, int>> sheet_pairs(int e) const; ///< face pairs edge e joins into one sheet
  bool closes_at(int e, int f) const; ///< whether face f's sheet closes at edge e
  void cache_planes();
  void find_touching();
  void build_bvh();
  void rank_faces();
  const Scene* m_scene = nullptr;
  std::vector<SkeletonVertex> m_vertices;
  std::vector<SkeletonEdge> m_edges;
  std::vector<SkeletonFace> m_faces;
  std::vector<std::vector<int>> m_in_plane;
  std::vector<int> m_hollow;
  std::vector<bool> m_closed; ///< per scene object
  std::vector<int> m_face_rank;
  std::vector<internal::Double3> m_point_d, m_normal_d, m_origin_d;
  std::vector<IntervalVector_3> m_point_iv, m_normal_iv, m_origin_iv;
  std::unique_ptr<Bvh> m_bvh;
  double m_extent = 1;
  std::array<double, 3> m_centre{};
};

} // namespace penumbra

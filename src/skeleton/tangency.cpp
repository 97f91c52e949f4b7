#include "penumbra/skeleton/internal/tangency.hpp"

#include "penumbra/skeleton/internal/exact3.hpp"
#include "penumbra/skeleton/internal/face_location.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace penumbra {

std::string_view to_string(Tangency t) {
  switch (t) {
  case Tangency::crossing:
    return "crossing";
  case Tangency::tangent:
    return "tangent";
  case Tangency::grazing:
    return "grazing";
  }
  return "?";
}

namespace {

using internal::Exact3;
using internal::sign_int;

/// Whether direction x (in the plane of face f) points strictly into f's angle at its vertex v.
template <class V>
bool strictly_in_angle(const SkeletonScene& s, int f, int v, const V& x) {
  using N = std::decay_t<decltype(x.x)>;
  const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
  std::size_t n = face.vertices.size(), i = 0;
  while (face.vertices[i] != v) ++i;
  const Point_3& p = s.point(v);
  Vector_3 next = s.point(face.vertices[(i + 1) % n]) - p, prev = s.point(face.vertices[(i + n - 1) % n]) - p;
  // The interior turns counter-clockwise (about the normal) from `next` to `prev`
  using L = Exact3<N>;
  auto nrm = L::lift_vector(face.normal);
  int a = sign_int(dot(cross(L::lift_vector(next), x), nrm));
  int b = sign_int(dot(cross(x, L::lift_vector(prev)), nrm));
  int turn = sgn(dot(cross(next, prev), face.normal));
  if (turn > 0) return a > 0 && b > 0;
  if (turn < 0) return a > 0 || b > 0;
  return a > 0; // a straight angle
}

template <class V>
Tangency vertex_tangency_impl(const SkeletonScene& s, int v, const V& d) {
  using N = std::decay_t<decltype(d.x)>;
  using L = Exact3<N>;
  bool grazing = false;
  const SkeletonVertex& sv = s.vertices()[static_cast<std::size_t>(v)];
  for (const VertexFan& fan : sv.fans) {
    std::vector<int> side;
    bool in_plane = false;
    for (int f : fan.faces) {
      int sd = sign_int(dot(internal::face_normal<N>(s, f), d));
      side.push_back(sd);
      in_plane = in_plane || sd == 0;
    }
    grazing = grazing || in_plane;
    if (!fan.closed) continue; // an open sheet never separates
    if (fan.flat) {
      if (side[0] != 0) return Tangency::crossing;
      continue;
    }
    if (fan.convex) {
      // Crossed iff d or -d points strictly into the cone
      bool all_pos = true, all_neg = true;
      for (std::size_t i = 0; i < side.size(); ++i) {
        int x = side[i] * fan.inner_side[i];
        all_pos = all_pos && x > 0;
        all_neg = all_neg && x < 0;
      }
      if (all_pos || all_neg) return Tangency::crossing;
      continue;
    }
    // Saddle: parity of the faces the half circle d -> w -> -d crosses, for a w whose plane with d
    // holds no edge direction (each edge direction excludes one w of the pencil w0 + k w1)
    if (in_plane) continue; // decided as the limit: not crossed (documented rule)
    bool along_edge = false;
    for (const Vector_3& u : fan.edge_directions)
      along_edge = along_edge || internal::is_zero_vector(cross(L::lift_vector(u), d));
    if (along_edge) continue;
    V w0 = cross(d, L::lift_vector(Vector_3{1, 0, 0}));
    if (internal::is_zero_vector(w0)) w0 = cross(d, L::lift_vector(Vector_3{0, 1, 0}));
    V w1 = cross(d, w0);
    for (int k = 0;; ++k) {
      if (k > static_cast<int>(fan.edge_directions.size()) + 1)
        throw std::logic_error("vertex_tangency: no generic half circle");
      V w = w0 + N(k) * w1;
      bool generic = true;
      for (const Vector_3& u : fan.edge_directions)
        generic = generic && sign_int(dot(cross(d, w), L::lift_vector(u))) != 0;
      if (!generic) continue;
      int crossings = 0;
      for (std::size_t i = 0; i < fan.faces.size(); ++i) {
        V nrm = internal::face_normal<N>(s, fan.faces[i]);
        // The half circle meets the face's plane at x = (n·w) d - (n·d) w, oriented to have a positive w part
        V x = dot(nrm, w) * d - dot(nrm, d) * w;
        if (side[i] > 0) x = N(-1) * x;
        if (strictly_in_angle(s, fan.faces[i], v, x)) ++crossings;
      }
      if (crossings % 2 == 1) return Tangency::crossing;
      break;
    }
  }
  return grazing ? Tangency::grazing : Tangency::tangent;
}

template <class V>
Tangency edge_tangency_impl(const SkeletonScene& s, int e, const V& d) {
  using N = std::decay_t<decltype(d.x)>;
  using L = Exact3<N>;
  const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
  Vector_3 dir = s.point(edge.v1) - s.point(edge.v0);
  V plane_normal = cross(d, L::lift_vector(dir));
  if (internal::is_zero_vector(plane_normal)) throw std::invalid_argument("edge_tangency: line parallel to the edge");
  int seen = 0;
  bool grazing = false;
  for (int f : edge.faces) {
    const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
    // Inward direction of the face across this edge: normal × (b - a) for the side a -> b
    std::size_t n = face.vertices.size(), i = 0;
    while (face.edges[i] != e) ++i;
    Vector_3 side_dir = s.point(face.vertices[(i + 1) % n]) - s.point(face.vertices[i]);
    int sd = sign_int(dot(plane_normal, L::lift_vector(cross(face.normal, side_dir))));
    if (sd == 0) {
      grazing = true;
      continue;
    }
    if (seen != 0 && seen != sd) return Tangency::crossing;
    seen = sd;
  }
  return grazing ? Tangency::grazing : Tangency::tangent;
}

template <class V>
bool lands_from_impl(const SkeletonScene& s, int x, bool is_vertex, const V& d) {
  using N = std::decay_t<decltype(d.x)>;
  auto front = [&](int f) { return sign_int(dot(internal::face_normal<N>(s, f), d)) > 0; };
  auto all_front = [&](const std::vector<int>& fs) { return std::all_of(fs.begin(), fs.end(), front); };
  auto some_front = [&](const std::vector<int>& fs) { return std::any_of(fs.begin(), fs.end(), front); };
  if (is_vertex) {
    for (const VertexFan& fan : s.vertices()[static_cast<std::size_t>(x)].fans) {
      if (!fan.closed) continue; // an open sheet never blocks
      bool object_corner = fan.convex && std::all_of(fan.inner_side.begin(), fan.inner_side.end(), [](int k) { return k < 0; });
      if (!(object_corner ? some_front(fan.faces) : all_front(fan.faces))) return false;
    }
    return true;
  }
  const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(x)];
  if (edge.faces.size() <= 2) return all_front(edge.faces);
  // Objects touching along the edge: one wedge per object with two faces there
  std::map<int, std::vector<int>> by_object;
  for (int f : edge.faces) by_object[s.scene().polygons[static_cast<std::size_t>(f)].object].push_back(f);
  for (const auto& [object, fs] : by_object) {
    if (fs.size() == 1) continue; // a thin polygon's side
    if (fs.size() > 2) {
      if (!all_front(fs)) return false;
      continue;
    }
    // Convex (an object's edge: each face behind the other's plane) iff face 1 extends behind face 0
    const SkeletonFace& f1 = s.faces()[static_cast<std::size_t>(fs[1])];
    std::size_t n = f1.vertices.size(), i = 0;
    while (f1.edges[i] != x) ++i;
    Vector_3 side_dir = s.point(f1.vertices[(i + 1) % n]) - s.point(f1.vertices[i]);
    Vector_3 inward1 = cross(f1.normal, side_dir);
    int c = sgn(dot(s.faces()[static_cast<std::size_t>(fs[0])].normal, inward1));
    if (!(c < 0 ? some_front(fs) : all_front(fs))) return false;
  }
  return true;
}

} // namespace

bool lands_from(const SkeletonScene& s, int x, bool is_vertex, const Vector_3& d) { return lands_from_impl(s, x, is_vertex, d); }
bool lands_from(const SkeletonScene& s, int x, bool is_vertex, const QuadraticVector_3& d) {
  return lands_from_impl(s, x, is_vertex, d);
}
bool lands_from(const SkeletonScene& s, int x, bool is_vertex, const internal::Double3& d) {
  return lands_from_impl(s, x, is_vertex, d);
}
Tangency vertex_tangency(const SkeletonScene& s, int v, const internal::Double3& d) { return vertex_tangency_impl(s, v, d); }
Tangency edge_tangency(const SkeletonScene& s, int e, const internal::Double3& d) { return edge_tangency_impl(s, e, d); }

Tangency vertex_tangency(const SkeletonScene& s, int v, const Vector_3& d) { return vertex_tangency_impl(s, v, d); }
Tangency vertex_tangency(const SkeletonScene& s, int v, const QuadraticVector_3& d) {
  return vertex_tangency_impl(s, v, d);
}
Tangency edge_tangency(const SkeletonScene& s, int e, const Vector_3& d) { return edge_tangency_impl(s, e, d); }
Tangency edge_tangency(const SkeletonScene& s, int e, const QuadraticVector_3& d) {
  return edge_tangency_impl(s, e, d);
}

} // namespace penumbra

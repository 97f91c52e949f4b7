#pragma once
// Where a point of a face's plane lies relative to the face: exact 2D winding with the dominant axis
// dropped (shared by the line trace and the point view).

#include "penumbra/skeleton/internal/exact3.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include <type_traits>

namespace penumbra::internal {

template <class N>
int compare_n(const N& a, const N& b) {
  return sign_int(N(a - b));
}

/// Scene vertex v, face f's normal and origin in N: exact references, lifted to QuadraticNumber, or
/// the scene's rounded copies (inexact mode).
template <class N>
decltype(auto) scene_point(const SkeletonScene& s, int v) {
  if constexpr (std::is_same_v<N, double>)
    return s.point_d(v);
  else
    return Exact3<N>::lift_point(s.point(v));
}
template <class N>
decltype(auto) face_normal(const SkeletonScene& s, int f) {
  if constexpr (std::is_same_v<N, double>)
    return s.normal_d(f);
  else
    return Exact3<N>::lift_vector(s.faces()[static_cast<std::size_t>(f)].normal);
}
template <class N>
decltype(auto) face_origin(const SkeletonScene& s, int f) {
  if constexpr (std::is_same_v<N, double>)
    return s.origin_d(f);
  else
    return Exact3<N>::lift_point(s.faces()[static_cast<std::size_t>(f)].origin);
}

/// Where a point of a face's plane lies relative to the face (2D, dropping the dominant axis).
struct Location {
  enum class Kind { outside, inside, on_vertex, on_edge } kind = Kind::outside;
  int index = 0; ///< the vertex or side (vertices[index] -> vertices[index+1]) of the face
};

template <class P>
Location locate_in_face(const SkeletonScene& s, const SkeletonFace& face, const P& x) {
  using N = std::decay_t<decltype(x.x)>;
  using L = Exact3<N>;
  int u = (face.axis + 1) % 3, w = (face.axis + 2) % 3;
  const N &xu = L::coord(x, u), &xw = L::coord(x, w);
  std::size_t n = face.vertices.size();
  int winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // The side's end points in N (in double: the scene's rounded copies)
    decltype(auto) a3 = scene_point<N>(s, face.vertices[i]);
    decltype(auto) b3 = scene_point<N>(s, face.vertices[(i + 1) % n]);
    const N &au = L::coord(a3, u), &aw = L::coord(a3, w), &bu = L::coord(b3, u), &bw = L::coord(b3, w);
    // Orientation of x relative to a -> b
    int o = sign_int(N((bu - au) * (xw - aw) - (bw - aw) * (xu - au)));
    int ya = compare_n(aw, xw), yb = compare_n(bw, xw);
    if (o == 0) {
      int xa = compare_n(au, xu), xb = compare_n(bu, xu);
      if (xa == 0 && ya == 0) return {Location::Kind::on_vertex, static_cast<int>(i)};
      if (xb == 0 && yb == 0) return {Location::Kind::on_vertex, static_cast<int>((i + 1) % n)};
      if (xa * xb <= 0 && ya * yb <= 0) return {Location::Kind::on_edge, static_cast<int>(i)};
    }
    // Winding number with half-open edges
    if (ya <= 0) {
      if (yb > 0 && o > 0) ++winding;
    } else if (yb <= 0 && o < 0) {
      --winding;
    }
  }
  return {winding != 0 ? Location::Kind::inside : Location::Kind::outside, 0};
}

} // namespace penumbra::internal

// The CGAL translation unit of the exact module's 2D polygon operations.
#include "penumbra/exact/polygon_2.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/convex_hull_2.h>

#include <type_traits>

namespace penumbra {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using ET = FT::ET;
using CPoint_2 = K::Point_2;
using CPolygon_2 = CGAL::Polygon_2<K>;
using CPolygon_with_holes_2 = CGAL::Polygon_with_holes_2<K>;

// CGAL picks gmpxx's mpq_class as Epeck's exact type when CGAL_USE_GMPXX is set (CGAL::CGAL
// sets it where gmpxx is found): then Rational passes in and out without conversion.
static_assert(std::is_same_v<ET, Rational>, "Epeck's exact number type is expected to be mpq_class");

FT to_ft(const Rational& q) { return FT(q); }

Rational to_rational(const FT& f) { return CGAL::exact(f); }

CPolygon_2 to_cgal(std::span<const Point_2> polygon) {
  CPolygon_2 p;
  for (const Point_2& v : polygon) p.push_back(CPoint_2(to_ft(v.x), to_ft(v.y)));
  return p;
}

CPolygon_2 to_cgal_ccw(std::span<const Point_2> polygon) {
  CPolygon_2 p = to_cgal(polygon);
  if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
  return p;
}

Rational area_of(const CPolygon_with_holes_2& p) {
  FT a = p.outer_boundary().area();
  for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area(); // holes are clockwise
  return to_rational(a);
}

std::vector<Point_2> from_cgal(const CPolygon_2& p) {
  std::vector<Point_2> out;
  out.reserve(p.size());
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) out.push_back({to_rational(v->x()), to_rational(v->y())});
  return out;
}

} // namespace

bool is_simple(std::span<const Point_2> polygon) {
  if (polygon.size() < 3) return false;
  return to_cgal(polygon).is_simple();
}

BoundedSide bounded_side(std::span<const Point_2> polygon, const Point_2& p) {
  CPolygon_2 poly = to_cgal(polygon);
  switch (poly.bounded_side(CPoint_2(to_ft(p.x), to_ft(p.y)))) {
  case CGAL::ON_BOUNDED_SIDE: return BoundedSide::inside;
  case CGAL::ON_BOUNDARY: return BoundedSide::on_boundary;
  case CGAL::ON_UNBOUNDED_SIDE: return BoundedSide::outside;
  }
  return BoundedSide::outside;
}

Rational intersection_area(std::span<const Point_2> a, std::span<const Point_2> b) {
  CPolygon_2 pa = to_cgal_ccw(a), pb = to_cgal_ccw(b);
  if (!CGAL::do_intersect(pa, pb)) return 0;
  std::vector<CPolygon_with_holes_2> pieces;
  CGAL::intersection(pa, pb, std::back_inserter(pieces));
  Rational total = 0;
  for (const auto& piece : pieces) total += area_of(piece);
  return total;
}

std::vector<PolygonWithHoles_2> difference(std::span<const Point_2> a, const std::vector<std::vector<Point_2>>& cutters) {
  // Join the cutters (aggregated sweep), then subtract their union from a
  CGAL::Polygon_set_2<K> result(to_cgal_ccw(a));
  if (!cutters.empty()) {
    std::vector<CPolygon_2> cs;
    cs.reserve(cutters.size());
    for (const std::vector<Point_2>& c : cutters) cs.push_back(to_cgal_ccw(c));
    CGAL::Polygon_set_2<K> blocked;
    blocked.join(cs.begin(), cs.end());
    result.difference(blocked);
  }
  std::vector<CPolygon_with_holes_2> pieces;
  result.polygons_with_holes(std::back_inserter(pieces));
  std::vector<PolygonWithHoles_2> out;
  out.reserve(pieces.size());
  for (const CPolygon_with_holes_2& piece : pieces) {
    PolygonWithHoles_2 p;
    p.outer = from_cgal(piece.outer_boundary());
    for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) p.holes.push_back(from_cgal(*h));
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Point_2> convex_hull(std::span<const Point_2> points) {
  std::vector<CPoint_2> in, hull;
  in.reserve(points.size());
  for (const Point_2& p : points) in.push_back(CPoint_2(to_ft(p.x), to_ft(p.y)));
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  std::vector<Point_2> out;
  out.reserve(hull.size());
  for (const CPoint_2& p : hull) out.push_back({to_rational(p.x()), to_rational(p.y())});
  return out;
}

} // namespace penumbra

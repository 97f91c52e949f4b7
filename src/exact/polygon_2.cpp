// The CGAL translation unit of the exact module's 2D polygon operations.
#include "penumbra/exact/polygon_2.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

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

} // namespace penumbra

#include "penumbra/formfactor/contour.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour_mpfr.hpp"
#include "penumbra/formfactor/internal/contour_impl.hpp"
#include "penumbra/scene/scene.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace penumbra {

Region3 whole_polygon(const Scene& scene, const Polygon& polygon) {
  Region3 r;
  r.loops.push_back(scene.points_of(polygon));
  r.plane_point = r.loops[0][0];
  r.normal = polygon.normal;
  return r;
}

std::vector<Degeneracy> DegeneracySet::list() const {
  std::vector<Degeneracy> out;
  for (Degeneracy d : DegeneracyCounts::all())
    if (has(d)) out.push_back(d);
  return out;
}

void DegeneracySet::count_into(DegeneracyCounts& counts) const {
  for (Degeneracy d : DegeneracyCounts::all())
    if (has(d)) counts.add(d);
}

std::string_view to_string(PointPosition p) {
  switch (p) {
  case PointPosition::in_front:
    return "in_front";
  case PointPosition::behind:
    return "behind";
  case PointPosition::in_plane:
    return "in_plane";
  case PointPosition::on_edge_line:
    return "on_edge_line";
  case PointPosition::at_vertex:
    return "at_vertex";
  }
  return "?";
}

namespace internal {

namespace {

/// Position of a point known to lie in the source's plane, relative to the loops' vertices and edge lines.
PointPosition classify_in_plane(std::span<const std::vector<Point_3>> loops, const Point_3& p) {
  bool on_line = false;
  for (const std::vector<Point_3>& loop : loops) {
    const std::size_t m = loop.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Point_3& a = loop[i];
      const Point_3& b = loop[(i + 1) % m];
      if (p == a) return PointPosition::at_vertex;
      if (!(a == b) && collinear(a, b, p)) on_line = true;
    }
  }
  return on_line ? PointPosition::on_edge_line : PointPosition::in_plane;
}

/// out = a - b, without temporaries.
void sub_into(Vector_3& out, const Point_3& a, const Point_3& b) {
  mpq_sub(out.x.get_mpq_t(), a.x.get_mpq_t(), b.x.get_mpq_t());
  mpq_sub(out.y.get_mpq_t(), a.y.get_mpq_t(), b.y.get_mpq_t());
  mpq_sub(out.z.get_mpq_t(), a.z.get_mpq_t(), b.z.get_mpq_t());
}

/// out = a·b, with one scratch value and no other temporaries.
void dot_into(Rational& out, const Vector_3& a, const Vector_3& b, Rational& scratch) {
  mpq_mul(out.get_mpq_t(), a.x.get_mpq_t(), b.x.get_mpq_t());
  mpq_mul(scratch.get_mpq_t(), a.y.get_mpq_t(), b.y.get_mpq_t());
  mpq_add(out.get_mpq_t(), out.get_mpq_t(), scratch.get_mpq_t());
  mpq_mul(scratch.get_mpq_t(), a.z.get_mpq_t(), b.z.get_mpq_t());
  mpq_add(out.get_mpq_t(), out.get_mpq_t(), scratch.get_mpq_t());
}

} // namespace

/// Clip each loop to n·(X - p) >= 0, as vectors R_i = V_i - p (prepare_contour's second half). A
/// loop with no vertex strictly in front is dropped, unless `keep_on_plane` and it lies wholly on
/// the plane n·(X - p) = 0.
void clip_to_receiver(std::span<const std::vector<Point_3>> loops, const Point_3& p, const Vector_3& n,
                      PreparedContour& out, bool keep_on_plane = false);

void prepare_contour(const Point_3& plane_point, const Vector_3& source_normal,
                     std::span<const std::vector<Point_3>> loops, const Point_3& p, const Vector_3& n,
                     PreparedContour& out) {
  if (n.is_zero()) throw std::invalid_argument("contour_form_factor: zero receiver normal");
  if (source_normal.is_zero()) throw std::invalid_argument("contour_form_factor: zero source normal");
  out.tags = DegeneracySet{};
  out.clipped = false;
  out.loop_count = 0;
  out.limit_directions = false;

  // Decide the side of the source's plane the point is on
  thread_local Vector_3 offset;
  thread_local Rational side_value, scratch;
  sub_into(offset, plane_point, p);
  dot_into(side_value, source_normal, offset, scratch);
  const int side = -sgn(side_value); // normal·(plane_point - p) < 0 iff p is in front
  if (side < 0) {
    out.position = PointPosition::behind;
    return;
  }
  if (side == 0) {
    out.position = classify_in_plane(loops, p);
    out.tags.add(Degeneracy::point_on_source_plane);
    if (out.position != PointPosition::in_plane) out.tags.add(Degeneracy::point_on_source_edge);
    return;
  }
  out.position = PointPosition::in_front;
  clip_to_receiver(loops, p, n, out);
}

void clip_to_receiver(std::span<const std::vector<Point_3>> loops, const Point_3& p, const Vector_3& n,
                      PreparedContour& out, bool keep_on_plane) {
  thread_local Rational scratch;
  // Form R_i = V_i - p exactly and clip each loop to the receiver's half-space n·R >= 0
  // (Sutherland-Hodgman; for a non-convex loop the output may run back and forth along the clip
  // line, which the contour sum integrates correctly: it is a line integral, additive on segments).
  // Storage is reused between calls, so the common case allocates nothing.
  thread_local std::vector<Vector_3> rs;
  thread_local std::vector<Rational> ds;
  thread_local std::vector<int> signs;
  for (const std::vector<Point_3>& loop : loops) {
    const std::size_t m = loop.size();
    if (m == 0) continue;
    if (out.loops.size() <= out.loop_count) out.loops.emplace_back();
    std::vector<Vector_3>& dst = out.loops[out.loop_count];
    if (dst.size() < m) dst.resize(m);
    if (ds.size() < m) ds.resize(m), signs.resize(m);
    int positive = 0, negative = 0;
    for (std::size_t i = 0; i < m; ++i) {
      sub_into(dst[i], loop[i], p);
      dot_into(ds[i], n, dst[i], scratch);
      signs[i] = sgn(ds[i]);
      positive += signs[i] > 0;
      negative += signs[i] < 0;
    }
    if (positive + negative < static_cast<int>(m)) out.tags.add(Degeneracy::grazing);
    if (negative > 0) out.clipped = true;
    if (positive == 0 && !(keep_on_plane && negative == 0)) continue; // nothing strictly in front of the receiver
    ++out.loop_count;
    if (negative == 0) {
      dst.resize(m);
      continue;
    }

    // Clip: move the vectors aside and write the clipped loop back
    if (rs.size() < m) rs.resize(m);
    for (std::size_t i = 0; i < m; ++i) std::swap(rs[i], dst[i]);
    std::size_t k = 0;
    auto slot = [&]() -> Vector_3& {
      if (dst.size() <= k) dst.emplace_back();
      return dst[k++];
    };
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = (i + 1) % m;
      if (signs[i] >= 0) slot() = rs[i];
      if (signs[i] * signs[j] < 0) {
        // Crossing point of the edge with the plane n·R = 0: R_i + t (R_j - R_i), t = d_i / (d_i - d_j)
        Rational t = ds[i] / (ds[i] - ds[j]);
        Vector_3 step = rs[j] - rs[i];
        slot() = rs[i] + t * step;
      }
    }
    dst.resize(k);
  }
}

void prepare_limit_contour(const Point_3& plane_point, const Vector_3& source_normal,
                           std::span<const std::vector<Point_3>> loops, const Point_3& v, const Vector_3& n,
                           const Vector_3& u, PreparedContour& out) {
  if (u.is_zero()) throw std::invalid_argument("limit_form_factor: zero direction u");
  prepare_contour(plane_point, source_normal, loops, v, n, out);
  if (out.position == PointPosition::in_front || out.position == PointPosition::behind) return;
  if (sgn(dot(source_normal, u)) <= 0) return; // v + δu is in the plane or behind it: F = 0

  // v in the plane, u toward the front: clip exactly, then take each R_i's limit direction. The
  // clip at v + δu is n·(X - v) >= δ n·u: when n·u < 0 it keeps a loop lying in the receiver's
  // tangent plane (the source's plane is that plane, faced from v + δu) for every δ
  clip_to_receiver(loops, v, n, out, sgn(dot(n, u)) < 0);
  out.limit_directions = true;
  const Vector_3 back = -u;
  thread_local std::vector<Vector_3> directions;
  for (std::size_t l = 0; l < out.loop_count; ++l) {
    std::vector<Vector_3>& loop = out.loops[l];
    const std::size_t m = loop.size();
    directions.clear();
    for (std::size_t i = 0; i < m; ++i) {
      const Vector_3& a = loop[i];
      const Vector_3& b = loop[(i + 1) % m];
      // V_i = v: the direction from v + δu is -u
      directions.push_back(a.is_zero() ? back : a);
      // v strictly inside the edge (R_i, R_{i+1} antiparallel): v itself on the edge, so that the
      // edge's term tends to π N̂·unit(u × (V_{i+1} - V_i))
      if (!a.is_zero() && !b.is_zero() && cross(a, b).is_zero() && sgn(dot(a, b)) < 0) directions.push_back(back);
    }
    loop.assign(directions.begin(), directions.end());
  }
}

} // namespace internal

namespace {

/// A prepared contour's value in double, with its exact position, tags and clipping.
ContourResult<Real> evaluate_in_double(const internal::PreparedContour& prepared, const Vector_3& n) {
  ContourResult<Real> r;
  const internal::ContourSum<Real> sum = internal::evaluate_contour<Real>(prepared, n);
  r.value = sum.value;
  r.magnitude = sum.magnitude;
  r.position = prepared.position;
  r.tags = prepared.tags;
  r.clipped = prepared.clipped;
  return r;
}

} // namespace

ContourResult<Real> limit_form_factor(const Point_3& plane_point, const Vector_3& source_normal,
                                      std::span<const std::vector<Point_3>> loops, const Point_3& v, const Vector_3& n,
                                      const Vector_3& u) {
  thread_local internal::PreparedContour prepared;
  internal::prepare_limit_contour(plane_point, source_normal, loops, v, n, u, prepared);
  return evaluate_in_double(prepared, n);
}

ContourResult<Real> limit_form_factor(const Region3& region, const Point_3& v, const Vector_3& n, const Vector_3& u) {
  return limit_form_factor(region.plane_point, region.normal, region.loops, v, n, u);
}

ContourResult<Real> contour_form_factor(const Point_3& plane_point, const Vector_3& source_normal,
                                        std::span<const std::vector<Point_3>> loops, const Point_3& p,
                                        const Vector_3& n) {
  thread_local internal::PreparedContour prepared;
  internal::prepare_contour(plane_point, source_normal, loops, p, n, prepared);
  return evaluate_in_double(prepared, n);
}

ContourResult<Real> contour_form_factor(const Region3& region, const Point_3& p, const Vector_3& n) {
  return contour_form_factor(region.plane_point, region.normal, region.loops, p, n);
}

std::optional<Precision> parse_precision(std::string_view text) {
  if (text == "double") return Precision{};
  constexpr std::string_view prefix = "mpfr:";
  if (text.substr(0, prefix.size()) != prefix) return std::nullopt;
  std::string_view digits = text.substr(prefix.size());
  unsigned bits = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), bits);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) return std::nullopt;
  if (bits < 16 || bits > 100000) return std::nullopt;
  return Precision{bits};
}

FormFactorValue form_factor(const Region3& region, const Point_3& p, const Vector_3& n, Precision precision) {
  FormFactorValue v;
  if (precision.is_double()) {
    ContourResult<Real> r = contour_form_factor(region, p, n);
    v.value = r.value;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", r.value);
    v.text = buf;
    v.position = r.position;
    v.tags = r.tags;
    v.clipped = r.clipped;
    return v;
  }
  MpfrContourResult r = contour_form_factor_mpfr(region, p, n, precision.mpfr_bits);
  v.value = r.value_as_double;
  v.difference_from_double = r.difference_from_double;
  v.text = r.text;
  v.position = r.position;
  v.tags = r.tags;
  v.clipped = r.clipped;
  return v;
}

} // namespace penumbra

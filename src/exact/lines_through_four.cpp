#include "penumbra/exact/lines_through_four.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace penumbra {

namespace {

Rational det(const Vector_3& x, const Vector_3& y, const Vector_3& z) { return dot(x, cross(y, z)); }

struct Quadratic {
  Rational a, b, c;
  std::array<Vector_3, 3> u, v; // n_i(t) = u_i + t v_i for the three other generators
  std::array<int, 3> other;     // their indices
};

// The quadratic f(t) = det[n_1(t), n_2(t), n_3(t)] for parameter line k (see the header)
Quadratic quadratic_on(const std::array<E4Generator, 4>& g, const std::array<PluckerLine, 4>& lines, int k) {
  Quadratic f;
  const Point_3& a_point = g[static_cast<std::size_t>(k)].p;
  const Vector_3& e = lines[static_cast<std::size_t>(k)].d;
  int j = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == k) continue;
    const PluckerLine& l = lines[static_cast<std::size_t>(i)];
    f.other[static_cast<std::size_t>(j)] = i;
    f.u[static_cast<std::size_t>(j)] = moment_about(l, a_point);
    f.v[static_cast<std::size_t>(j)] = cross(l.d, e);
    ++j;
  }
  const auto& [u1, u2, u3] = f.u;
  const auto& [v1, v2, v3] = f.v;
  f.c = det(u1, u2, u3);
  f.b = det(v1, u2, u3) + det(u1, v2, u3) + det(u1, u2, v3);
  f.a = det(v1, v2, u3) + det(v1, u2, v3) + det(u1, v2, v3);
  return f;
}

// Whether the planes through the point at infinity of the parameter line (direction e) and the other
// generators coincide, or are undefined (a generator parallel to e): then every line through that
// point in the common plane is a transversal. Plane i is v_i·X = v_i·p_i; parallel distinct planes
// meet in a line at infinity, a single transversal, so offsets count.
bool pencil_at_infinity(const std::array<E4Generator, 4>& g, const Quadratic& f) {
  std::vector<std::array<Rational, 4>> planes;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vector_3& v = f.v[i];
    if (v.is_zero()) continue;
    const Point_3& p = g[static_cast<std::size_t>(f.other[i])].p;
    planes.push_back({v.x, v.y, v.z, dot(v, p - Point_3{0, 0, 0})});
  }
  for (std::size_t i = 0; i < planes.size(); ++i)
    for (std::size_t j = i + 1; j < planes.size(); ++j)
      for (std::size_t r = 0; r < 4; ++r)
        for (std::size_t c = r + 1; c < 4; ++c)
          if (planes[i][r] * planes[j][c] != planes[i][c] * planes[j][r]) return false;
  return true;
}

// Parameter of the point where the transversal X + sD meets generator g (coplanar with it), or
// nullopt when it is parallel to g
std::optional<QuadraticNumber> parameter_on(const E4Generator& g, const QuadraticPoint_3& x,
                                            const QuadraticVector_3& d) {
  QuadraticVector_3 w = cross(lift(g.q - g.p), d);
  if (w.is_zero()) return std::nullopt;
  QuadraticVector_3 r = cross(x - lift(g.p), d);
  return dot(r, w) / dot(w, w);
}

} // namespace

E4Result lines_through_four(const std::array<E4Generator, 4>& generators) {
  E4Result result;
  std::array<PluckerLine, 4> lines;
  for (std::size_t i = 0; i < 4; ++i) lines[i] = PluckerLine::through(generators[i].p, generators[i].q);

  // Find a parameter line on which f is not identically zero
  int k = 0;
  Quadratic f;
  for (; k < 4; ++k) {
    f = quadratic_on(generators, lines, k);
    if (sgn(f.a) != 0 || sgn(f.b) != 0 || sgn(f.c) != 0) break;
  }
  if (k == 4) {
    result.kind = E4Result::Kind::infinitely_many;
    result.family = E4Result::Family::quadric;
    result.parameter_line = 0;
    return result;
  }
  result.parameter_line = k;
  result.a = f.a;
  result.b = f.b;
  result.c = f.c;
  result.discriminant = f.b * f.b - 4 * f.a * f.c;

  // Solve f(t) = 0 exactly, roots in increasing order
  std::vector<QuadraticNumber> roots;
  if (sgn(f.a) != 0) {
    Rational mid = -f.b / (2 * f.a);
    int disc = sgn(result.discriminant);
    if (disc == 0) {
      roots.emplace_back(mid);
    } else if (disc > 0) {
      Rational half_width = 1 / (2 * abs(f.a));
      roots.emplace_back(mid, -half_width, result.discriminant);
      roots.emplace_back(mid, half_width, result.discriminant);
    }
  } else if (sgn(f.b) != 0) {
    Rational root = -f.c / f.b;
    roots.emplace_back(root);
    result.roots_at_infinity = 1;
  } else {
    result.roots_at_infinity = 2;
  }

  // A root at infinity where the three planes coincide: a pencil of lines parallel to line k
  if (result.roots_at_infinity > 0 && pencil_at_infinity(generators, f)) {
    result.kind = E4Result::Kind::infinitely_many;
    result.family = E4Result::Family::pencil_at_infinity;
    return result;
  }

  // Build the transversal through each root's point
  const E4Generator& gk = generators[static_cast<std::size_t>(k)];
  for (const QuadraticNumber& t : roots) {
    QuadraticPoint_3 x = lift(gk.p) + t * lift(gk.q - gk.p);
    std::array<QuadraticVector_3, 3> n;
    // Normals scaled by the root's denominator (2a or b), which keeps their coordinates integral for
    // integral input; a common factor changes neither the direction's line nor the t_i ratios
    Rational scale = sgn(f.a) != 0 ? Rational(2 * f.a) : f.b;
    QuadraticNumber scaled_t = t * QuadraticNumber(scale);
    for (std::size_t i = 0; i < 3; ++i) n[i] = lift(scale * f.u[i]) + scaled_t * lift(f.v[i]);
    std::optional<QuadraticVector_3> d;
    for (auto [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      QuadraticVector_3 c = cross(n[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(j)]);
      if (!c.is_zero()) {
        d = c;
        break;
      }
    }
    if (!d) {
      // The three planes through x coincide or x lies on two generators: a pencil of transversals
      result.kind = E4Result::Kind::infinitely_many;
      result.family = E4Result::Family::pencil;
      result.lines.clear();
      return result;
    }
    E4Line line{x, *d, {}, {}};
    for (std::size_t i = 0; i < 4; ++i) {
      const E4Generator& g = generators[i];
      std::optional<QuadraticNumber> ti =
          static_cast<int>(i) == k ? std::optional<QuadraticNumber>(t) : parameter_on(g, x, *d);
      line.t[i] = ti;
      if (ti) line.meets[i] = lift(g.p) + *ti * lift(g.q - g.p);
    }
    result.lines.push_back(line);
  }

  // Order along generator 0 when both lines meet it at finite points
  if (result.lines.size() == 2 && result.lines[0].t[0] && result.lines[1].t[0] &&
      compare(*result.lines[0].t[0], *result.lines[1].t[0]) > 0)
    std::swap(result.lines[0], result.lines[1]);

  switch (result.lines.size()) {
  case 0:
    result.kind = E4Result::Kind::none;
    break;
  case 1:
    result.kind = E4Result::Kind::one;
    break;
  default:
    result.kind = E4Result::Kind::two;
    break;
  }
  return result;
}

namespace {

bool certainly_nonzero(const IntervalVector_3& x) {
  for (const Interval* c : {&x.x, &x.y, &x.z}) {
    int s = certain_sign(*c);
    if (s == 1 || s == -1) return true;
  }
  return false;
}

/// The parameter certainly lies outside the open interval (0, 1).
bool outside_unit(const Interval& t) { return t.hi <= 0 || t.lo >= 1; }

} // namespace

bool certainly_none_inside(const std::array<E4Generator, 4>& g) {
  std::array<IntervalVector_3, 4> p, q;
  for (std::size_t i = 0; i < 4; ++i) {
    p[i] = to_interval(g[i].p);
    q[i] = to_interval(g[i].q);
  }
  return certainly_none_inside(p, q);
}

bool certainly_none_inside(const std::array<IntervalVector_3, 4>& p, const std::array<IntervalVector_3, 4>& q) {
  // quadratic_on(g, lines, 0) in intervals: n_i(t) = u_i + t v_i, f(t) = det[n_1, n_2, n_3]
  std::array<IntervalVector_3, 4> d;
  for (std::size_t i = 0; i < 4; ++i) d[i] = q[i] - p[i];
  std::array<IntervalVector_3, 3> u, v;
  for (std::size_t i = 1; i < 4; ++i) {
    // moment_about(line i, p_0) = p_i × d_i - p_0 × d_i = (p_i - p_0) × d_i
    u[i - 1] = cross(p[i] - p[0], d[i]);
    v[i - 1] = cross(d[i], d[0]);
  }
  auto det3 = [](const IntervalVector_3& x, const IntervalVector_3& y, const IntervalVector_3& z) {
    return dot(x, cross(y, z));
  };
  Interval c = det3(u[0], u[1], u[2]);
  Interval b = det3(v[0], u[1], u[2]) + det3(u[0], v[1], u[2]) + det3(u[0], u[1], v[2]);
  Interval a = det3(v[0], v[1], u[2]) + det3(v[0], u[1], v[2]) + det3(u[0], v[1], v[2]);
  int sa = certain_sign(a);
  if (sa == 0 || sa == uncertain) return false; // f may vanish on generator 0, or a root may be at infinity
  Interval disc = b * b - Interval::point(4) * a * c;
  int sd = certain_sign(disc);
  if (sd < 0) return true; // no real root: no transversal
  if (sd != 1) return false;
  Interval root{interval_detail::down(std::sqrt(disc.lo)), interval_detail::up(std::sqrt(disc.hi))};
  Interval two_a = Interval::point(2) * a;
  for (const Interval& t : {(-b - root) / two_a, (-b + root) / two_a}) {
    // The transversal exists (no pencil): some pair of the planes n_i(t) certainly crosses
    std::array<IntervalVector_3, 3> n;
    for (std::size_t i = 0; i < 3; ++i) n[i] = u[i] + t * v[i];
    std::optional<IntervalVector_3> dir;
    for (auto [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      IntervalVector_3 x = cross(n[static_cast<std::size_t>(i)], n[static_cast<std::size_t>(j)]);
      if (!dir && certainly_nonzero(x)) dir = x;
    }
    if (!dir) return false;
    if (outside_unit(t)) continue; // it misses generator 0 inside
    // Where it meets generators 1-3 (parameter_on): one certainly outside (0, 1), or certainly
    // parallel, dismisses it; any nonzero cross product above is the same line
    IntervalVector_3 x = p[0] + t * d[0];
    bool dismissed = false;
    for (std::size_t i = 1; i < 4 && !dismissed; ++i) {
      IntervalVector_3 w = cross(d[i], *dir);
      if (w.x.is_zero() && w.y.is_zero() && w.z.is_zero()) {
        dismissed = true; // parallel to generator i: no finite meeting point
        continue;
      }
      if (!certainly_nonzero(w)) continue;
      Interval ti = dot(cross(x - p[i], *dir), w) / dot(w, w);
      dismissed = outside_unit(ti);
    }
    if (!dismissed) return false;
  }
  return true;
}

Sign side(const E4Line& transversal, const PluckerLine& l) {
  // Plücker coordinates of the transversal: (D, X × D)
  QuadraticVector_3 x{transversal.point.x, transversal.point.y, transversal.point.z};
  QuadraticVector_3 m = cross(x, transversal.direction);
  return sign_of(dot(transversal.direction, lift(l.m)) + dot(lift(l.d), m));
}

} // namespace penumbra

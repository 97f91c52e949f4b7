#include "penumbra/radiosity/hsa91.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace penumbra {

namespace {

using Vec = std::array<double, 3>;
using Clock = std::chrono::steady_clock;

double mean(const Rgb& c) { return (c[0] + c[1] + c[2]) / 3; }

Vec to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

Point_3 midpoint(const Point_3& a, const Point_3& b) {
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
}

struct Link {
  int source = 0;
  double ff = 0;     ///< unoccluded form factor, averaged over the receiver
  double spread = 0; ///< how much the point form factor varies over the receiver (max - min)
  double vis = 1;    ///< visibility factor in [0, 1]
};

struct Element {
  int polygon = 0; ///< index into Scene::polygons
  int root_pair_key = 0;
  std::array<Point_3, 3> corners; ///< exact: midpoints of exact points stay exact
  std::array<Vec, 3> corners_real;
  Vec centroid;
  double area = 0;
  int level = 0;
  int parent = -1;
  std::array<int, 4> children{-1, -1, -1, -1};
  Rgb rho{}, emission{}; ///< reflectance; emitted radiosity E = π L_e
  Rgb b{}, b_previous{}; ///< radiosity
  Rgb gathered{};        ///< irradiance gathered through this element's own links
  Rgb irradiance{};      ///< leaves: total irradiance after push
  std::vector<Link> links;
  bool leaf() const { return children[0] < 0; }
};

class Solver {
public:
  Solver(const Scene& scene, const Hsa91Options& o, const Progress& progress)
      : m_scene(scene), m_o(o), m_progress(progress), m_shafts(scene), m_rays(scene) {}

  Hsa91Result run();
  void classify_pairs();
  void initial_links();

private:
  // --- Elements -----------------------------------------------------------------------------

  void make_roots() {
    for (std::size_t i = 0; i < m_scene.polygons.size(); ++i) {
      const Polygon& p = m_scene.polygons[i];
      const Material& m = m_scene.materials[static_cast<std::size_t>(p.material)];
      std::vector<Point_3> pts = m_scene.points_of(p);
      int axis = dominant_axis(p.normal);
      const Rational& c = axis == 0 ? p.normal.x : axis == 1 ? p.normal.y : p.normal.z;
      std::vector<Point_2> flat;
      for (const Point_3& v : pts) flat.push_back(project(v, axis, sgn(c) < 0));
      auto tris = internal::ear_clip(flat);
      if (!tris) throw std::logic_error("hsa91: a polygon could not be triangulated");
      std::vector<int> roots;
      for (const auto& t : *tris) {
        Element e;
        e.polygon = static_cast<int>(i);
        e.corners = {pts[static_cast<std::size_t>(t[0])], pts[static_cast<std::size_t>(t[1])], pts[static_cast<std::size_t>(t[2])]};
        e.rho = m.kd;
        for (int k = 0; k < 3; ++k) e.emission[static_cast<std::size_t>(k)] = std::numbers::pi * m.ke[static_cast<std::size_t>(k)];
        finish(e);
        roots.push_back(static_cast<int>(m_elements.size()));
        m_elements.push_back(std::move(e));
      }
      m_roots.push_back(std::move(roots));
      m_total_area += p.area;
    }
  }

  void finish(Element& e) {
    for (std::size_t k = 0; k < 3; ++k) e.corners_real[k] = to_vec(e.corners[k]);
    for (std::size_t c = 0; c < 3; ++c)
      e.centroid[c] = (e.corners_real[0][c] + e.corners_real[1][c] + e.corners_real[2][c]) / 3;
    Vector_3 n = cross(e.corners[1] - e.corners[0], e.corners[2] - e.corners[0]);
    e.area = std::sqrt(to_real(dot(n, n))) / 2;
    e.b = e.emission;
  }

  /// 4-way midpoint split; children keep the parent's orientation.
  void subdivide(int index) {
    if (!m_elements[static_cast<std::size_t>(index)].leaf()) return;
    Element parent = m_elements[static_cast<std::size_t>(index)];
    const auto& c = parent.corners;
    Point_3 m01 = midpoint(c[0], c[1]), m12 = midpoint(c[1], c[2]), m20 = midpoint(c[2], c[0]);
    std::array<std::array<Point_3, 3>, 4> parts = {{{c[0], m01, m20}, {m01, c[1], m12}, {m20, m12, c[2]}, {m01, m12, m20}}};
    for (int k = 0; k < 4; ++k) {
      Element child;
      child.polygon = parent.polygon;
      child.corners = parts[static_cast<std::size_t>(k)];
      child.level = parent.level + 1;
      child.parent = index;
      child.rho = parent.rho;
      child.emission = parent.emission;
      finish(child);
      child.b = parent.b;
      m_elements[static_cast<std::size_t>(index)].children[static_cast<std::size_t>(k)] = static_cast<int>(m_elements.size());
      m_elements.push_back(std::move(child));
    }
  }

  // --- Links --------------------------------------------------------------------------------

  /// Area-averaged form factor F_{r->s} = (1/A_r) ∫_r F(x -> s) dx: the point-to-triangle
  /// contour formula at the 3-point Gauss rule of the receiver (barycentric 2/3, 1/6, 1/6; exact
  /// for quadratics). F(x -> s) grows like log near a shared edge, so where the two triangles are
  /// close compared to their size the receiver is split (in the rule only) up to 3 times.
  double form_factor(const Element& r, const Element& s) const {
    const Vec& sn = m_unit_normals[static_cast<std::size_t>(s.polygon)];
    const Vec& rn = m_unit_normals[static_cast<std::size_t>(r.polygon)];
    double size_s = std::sqrt(s.area);
    return average_ff(r.corners_real, s, sn, rn, size_s, 3);
  }

  double average_ff(const std::array<Vec, 3>& t, const Element& s, const Vec& sn, const Vec& rn, double size_s, int depth) const {
    Vec c;
    for (std::size_t k = 0; k < 3; ++k) c[k] = (t[0][k] + t[1][k] + t[2][k]) / 3;
    Vec e1 = {t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]}, e2 = {t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]};
    Vec n = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double size_r = std::sqrt(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 2);
    double d = std::sqrt((c[0] - s.centroid[0]) * (c[0] - s.centroid[0]) + (c[1] - s.centroid[1]) * (c[1] - s.centroid[1]) +
                         (c[2] - s.centroid[2]) * (c[2] - s.centroid[2]));
    if (depth > 0 && d < 2 * (size_r + size_s)) {
      // Split the rule's triangle 4 ways at its midpoints
      auto mid = [](const Vec& a, const Vec& b) { return Vec{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; };
      Vec m01 = mid(t[0], t[1]), m12 = mid(t[1], t[2]), m20 = mid(t[2], t[0]);
      return (average_ff({t[0], m01, m20}, s, sn, rn, size_s, depth - 1) + average_ff({m01, t[1], m12}, s, sn, rn, size_s, depth - 1) +
              average_ff({m20, m12, t[2]}, s, sn, rn, size_s, depth - 1) + average_ff({m01, m12, m20}, s, sn, rn, size_s, depth - 1)) /
             4;
    }
    double sum = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      Vec x;
      for (std::size_t i = 0; i < 3; ++i) x[i] = (4 * t[k][i] + t[(k + 1) % 3][i] + t[(k + 2) % 3][i]) / 6;
      sum += contour_form_factor_real(s.corners_real, sn, x, rn);
    }
    return sum / 3;
  }

  double visibility(const Element& r, const Element& s, std::uint64_t salt) {
    if (!m_pair_occludable.at(pair_key(r.polygon, s.polygon))) return 1;
    // Jittered points on both triangles, paired stratum by stratum
    std::mt19937_64 rng(m_o.seed * 0x9E3779B97F4A7C15ull ^ salt);
    std::uniform_real_distribution<double> u01(0, 1);
    auto sample = [&](const Element& e) {
      double a = u01(rng), b = u01(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vec &p0 = e.corners_real[0], &p1 = e.corners_real[1], &p2 = e.corners_real[2];
      return Vec{p0[0] + a * (p1[0] - p0[0]) + b * (p2[0] - p0[0]), p0[1] + a * (p1[1] - p0[1]) + b * (p2[1] - p0[1]),
                 p0[2] + a * (p1[2] - p0[2]) + b * (p2[2] - p0[2])};
    };
    int clear = 0;
    for (int k = 0; k < m_o.rays_per_link; ++k) {
      // Sequenced: as two arguments of one call their order would be the compiler's (GCC and clang differ)
      Vec on_s = sample(s);
      Vec on_r = sample(r);
      clear += !m_rays.occluded(on_r, on_s, r.polygon, s.polygon);
    }
    m_stats.rays += static_cast<std::uint64_t>(m_o.rays_per_link);
    return static_cast<double>(clear) / m_o.rays_per_link;
  }

  long pair_key(int a, int b) const { return static_cast<long>(a) * static_cast<long>(m_scene.polygons.size()) + b; }

  /// Point form factors at the receiver's 3-point Gauss rule: their spread says how unevenly the
  /// source lights the receiver. Where the two are close compared to their size the spread of 3
  /// points underestimates it (F grows like log near a shared edge): then the mean counts instead.
  double spread(const Element& r, const Element& s, double ff) const {
    const Vec& sn = m_unit_normals[static_cast<std::size_t>(s.polygon)];
    const Vec& rn = m_unit_normals[static_cast<std::size_t>(r.polygon)];
    double lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < 3; ++k) {
      Vec x;
      for (std::size_t i = 0; i < 3; ++i)
        x[i] = (4 * r.corners_real[k][i] + r.corners_real[(k + 1) % 3][i] + r.corners_real[(k + 2) % 3][i]) / 6;
      double f = contour_form_factor_real(s.corners_real, sn, x, rn);
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    double d2 = 0;
    for (std::size_t i = 0; i < 3; ++i) d2 += (r.centroid[i] - s.centroid[i]) * (r.centroid[i] - s.centroid[i]);
    double size = std::sqrt(r.area) + std::sqrt(s.area);
    return d2 < size * size ? std::max(hi - lo, ff) : hi - lo;
  }

  bool can_split(const Element& e) const { return e.area / 4 >= m_min_area && e.level < 12; }

  /// The radiosity scale of a source for refinement: a source darker than B_ref counts as B_ref, so
  /// that geometry is refined where it matters before the light arrives.
  double source_scale(const Element& s) const { return std::max(mean(s.b), m_b_ref); }

  /// Spread of the radiosity of a subdivided source's children: a coarse link would average it.
  double source_variation(const Element& s) const {
    if (s.leaf()) return 0;
    double lo = 1e300, hi = -1e300;
    for (int k : s.children) {
      double b = mean(m_elements[static_cast<std::size_t>(k)].b);
      lo = std::min(lo, b);
      hi = std::max(hi, b);
    }
    return hi - lo;
  }

  enum class Split { none, receiver, source };

  /// BF refinement oracle [HSA91], with the errors a link would carry: the receiver unevenly lit
  /// (ρ B spread), a shadow boundary crossing the pair (ρ B F with 0 < V < 1), a source whose
  /// radiosity varies (ρ F ΔB). The larger splittable element goes.
  Split oracle(const Element& r, const Element& s, const Link& l) const {
    double rho = mean(r.rho), scale = source_scale(s);
    bool split_r = can_split(r), split_s = can_split(s) || !s.leaf();
    if (rho * scale * l.spread > m_threshold && split_r) return Split::receiver;
    bool partial = l.vis > 0 && l.vis < 1;
    if (partial && rho * scale * l.ff > m_threshold && (split_r || split_s))
      return split_r && (r.area >= s.area || !split_s) ? Split::receiver : Split::source;
    if (rho * l.ff * source_variation(s) > m_threshold && split_s) return Split::source;
    return Split::none;
  }

  /// HSA91 Refine: link r (receiver) to s (source), subdividing while the oracle asks for it.
  void refine(int r, int s) {
    Link link;
    {
      const Element& re = m_elements[static_cast<std::size_t>(r)];
      const Element& se = m_elements[static_cast<std::size_t>(s)];
      link.source = s;
      link.ff = form_factor(re, se);
      if (link.ff <= 0) return;
      link.spread = spread(re, se, link.ff);
      link.vis = visibility(re, se, static_cast<std::uint64_t>(r) * 1000003u + static_cast<std::uint64_t>(s));
    }
    Split split = oracle(m_elements[static_cast<std::size_t>(r)], m_elements[static_cast<std::size_t>(s)], link);
    if (split == Split::none) {
      m_elements[static_cast<std::size_t>(r)].links.push_back(link);
      return;
    }
    int target = split == Split::receiver ? r : s;
    subdivide(target);
    std::array<int, 4> kids = m_elements[static_cast<std::size_t>(target)].children;
    for (int k : kids) {
      if (split == Split::receiver) refine(k, s);
      else refine(r, k);
    }
  }

  /// Re-examine every link with the current radiosity; returns how many were refined.
  int rerefine() {
    int refined = 0;
    std::size_t n = m_elements.size();
    for (std::size_t r = 0; r < n; ++r) {
      std::vector<Link> keep, redo;
      for (const Link& l : m_elements[r].links) {
        bool split = oracle(m_elements[r], m_elements[static_cast<std::size_t>(l.source)], l) != Split::none;
        (split ? redo : keep).push_back(l);
      }
      if (redo.empty()) continue;
      m_elements[r].links = keep;
      for (const Link& l : redo) refine(static_cast<int>(r), l.source);
      refined += static_cast<int>(redo.size());
    }
    return refined;
  }

  // --- Gather and push-pull -----------------------------------------------------------------

  void gather() {
    parallel_for(m_elements.size(), static_cast<unsigned>(std::max(1, m_o.threads)), [&](std::size_t i, unsigned) {
      Element& e = m_elements[i];
      Rgb h{0, 0, 0};
      for (const Link& l : e.links) {
        const Rgb& b = m_elements[static_cast<std::size_t>(l.source)].b;
        for (int k = 0; k < 3; ++k) h[static_cast<std::size_t>(k)] += l.ff * l.vis * b[static_cast<std::size_t>(k)];
      }
      e.gathered = h;
    });
  }

  /// Push irradiance down, pull radiosity up (area-weighted); returns the element's radiosity.
  Rgb push_pull(int index, const Rgb& down) {
    Element& e = m_elements[static_cast<std::size_t>(index)];
    Rgb h;
    for (int k = 0; k < 3; ++k) h[static_cast<std::size_t>(k)] = down[static_cast<std::size_t>(k)] + e.gathered[static_cast<std::size_t>(k)];
    Rgb b{0, 0, 0};
    if (e.leaf()) {
      e.irradiance = h;
      for (std::size_t c = 0; c < 3; ++c) b[c] = e.emission[c] + e.rho[c] * h[c];
    } else {
      std::array<int, 4> kids = e.children;
      double area = e.area;
      for (int k : kids) {
        Rgb bk = push_pull(k, h);
        double w = m_elements[static_cast<std::size_t>(k)].area / area;
        for (int c = 0; c < 3; ++c) b[static_cast<std::size_t>(c)] += w * bk[static_cast<std::size_t>(c)];
      }
    }
    m_elements[static_cast<std::size_t>(index)].b = b;
    return b;
  }

  /// One gather and push-pull; returns the largest change of a leaf's radiosity relative to the
  /// largest reflected radiosity B - E (relative to max B, a light far brighter than the walls would
  /// stop the iteration while the interreflection is still far from converged).
  double iterate() {
    for (Element& e : m_elements) e.b_previous = e.b;
    gather();
    for (const std::vector<int>& roots : m_roots)
      for (int r : roots) push_pull(r, {0, 0, 0});
    double change = 0, b_max = 0;
    for (const Element& e : m_elements) {
      if (!e.leaf()) continue;
      for (int c = 0; c < 3; ++c) {
        change = std::max(change, std::abs(e.b[static_cast<std::size_t>(c)] - e.b_previous[static_cast<std::size_t>(c)]));
        b_max = std::max(b_max, e.b[static_cast<std::size_t>(c)] - e.emission[static_cast<std::size_t>(c)]);
      }
    }
    return b_max > 0 ? change / b_max : 0;
  }

  /// After the direct gather: every further bounce multiplies reflected radiosity by at most ρ_max
  /// (a receiver's form factors sum to at most 1), so all interreflection adds at most
  /// ρ_max/(1-ρ_max) · max(ρ H). If that is below eps of the mean radiosity of the lit surfaces (the
  /// adaptation level the eye sees), no bounce can be seen: skip them (the effects a scene calls for).
  void skip_invisible_bounces() {
    double rho_max = 0, reflected_max = 0, weighted = 0, area = 0;
    for (const Element& e : m_elements) {
      if (!e.leaf()) continue;
      for (std::size_t c = 0; c < 3; ++c) {
        rho_max = std::max(rho_max, e.rho[c]);
        reflected_max = std::max(reflected_max, e.rho[c] * e.irradiance[c]);
      }
      if (mean(e.emission) > 0) continue;
      weighted += mean(e.b) * e.area;
      area += e.area;
    }
    if (rho_max >= 1 || area == 0) return;
    double bound = reflected_max * rho_max / (1 - rho_max), adaptation = weighted / area;
    if (!(bound < m_o.eps * adaptation)) return;
    m_bounce = false;
    std::ostringstream os;
    os << "interreflection is at most " << bound << " (rho_max " << rho_max << "), below eps " << m_o.eps
       << " of the mean surface radiosity " << adaptation << ": no bounce can be seen, one gather of direct light";
    m_stats.bounce_reason = os.str();
  }

  SolutionMesh mesh() const;
  void energy(Hsa91Result& out) const;

  const Scene& m_scene;
  Hsa91Options m_o;
  Progress m_progress;
  ShaftCuller m_shafts;
  RayCaster m_rays;
  std::vector<Element> m_elements;
  std::vector<std::vector<int>> m_roots; ///< per scene polygon, its root triangles
  std::map<long, bool> m_pair_occludable;
  std::vector<Vec> m_unit_normals; ///< per scene polygon
  double m_total_area = 0, m_min_area = 0, m_threshold = 0, m_b_ref = 0;
  bool m_bounce = true;
  Hsa91Stats m_stats;
};

SolutionMesh Solver::mesh() const {
  // Leaves per polygon; a vertex's radiance is the area-weighted mean of the leaves at it
  SolutionMesh m;
  for (std::size_t pi = 0; pi < m_roots.size(); ++pi) {
    std::map<Point_3, int, LessXYZ> index;
    std::vector<Rgb> sum;
    std::vector<double> weight;
    std::size_t base = m.positions.size();
    std::vector<int> stack(m_roots[pi].rbegin(), m_roots[pi].rend());
    while (!stack.empty()) {
      const Element& e = m_elements[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      if (!e.leaf()) {
        for (int k = 3; k >= 0; --k) stack.push_back(e.children[static_cast<std::size_t>(k)]);
        continue;
      }
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = index.try_emplace(e.corners[static_cast<std::size_t>(k)], static_cast<int>(base + index.size()));
        if (fresh) {
          m.positions.push_back(to_vec(e.corners[static_cast<std::size_t>(k)]));
          sum.push_back({0, 0, 0});
          weight.push_back(0);
        }
        std::size_t local = static_cast<std::size_t>(it->second) - base;
        for (int c = 0; c < 3; ++c) sum[local][static_cast<std::size_t>(c)] += e.area * e.b[static_cast<std::size_t>(c)];
        weight[local] += e.area;
        tri[static_cast<std::size_t>(k)] = it->second;
      }
      m.triangles.push_back(tri);
      m.triangle_polygon.push_back(m_scene.polygons[pi].number);
      m.triangle_level.push_back(e.level);
      m.triangle_emitter.push_back(mean(e.emission) > 0);
    }
    for (std::size_t v = 0; v < sum.size(); ++v) {
      Rgb radiance;
      for (int c = 0; c < 3; ++c) radiance[static_cast<std::size_t>(c)] = sum[v][static_cast<std::size_t>(c)] / weight[v] / std::numbers::pi;
      m.radiance.push_back(radiance);
    }
  }
  return m;
}

void Solver::energy(Hsa91Result& out) const {
  // Emitted E·A, absorbed (1-ρ)·H·A, and escaped: the part of each leaf's outgoing power B·A that
  // its links (and its ancestors') do not deliver to a surface, B·A·(1 - Σ F·V)
  for (std::size_t i = 0; i < m_elements.size(); ++i) {
    const Element& e = m_elements[i];
    if (!e.leaf()) continue;
    double fsum = 0;
    for (int a = static_cast<int>(i); a >= 0; a = m_elements[static_cast<std::size_t>(a)].parent)
      for (const Link& l : m_elements[static_cast<std::size_t>(a)].links) {
        fsum += l.ff * l.vis;
        int source_polygon = m_elements[static_cast<std::size_t>(l.source)].polygon;
        out.area_form_factors[{e.polygon, source_polygon}] += e.area * l.ff * l.vis;
      }
    for (int c = 0; c < 3; ++c) {
      std::size_t k = static_cast<std::size_t>(c);
      out.emitted_rgb[k] += e.emission[k] * e.area;
      out.absorbed_rgb[k] += (1 - e.rho[k]) * e.irradiance[k] * e.area;
      out.escaped_rgb[k] += e.b[k] * e.area * std::max(0.0, 1 - fsum);
    }
  }
  // Scene units are millimetres or metres as the file has them: powers are per unit² of the file
  out.energy.emitted_w = mean(out.emitted_rgb);
  out.energy.absorbed_w = mean(out.absorbed_rgb);
  out.energy.escaped_w = mean(out.escaped_rgb);
}

/// Which polygon pairs exchange light, and which of those can be blocked (exact shaft test).
void Solver::classify_pairs() {
  std::size_t np = m_scene.polygons.size();
  PhaseProgress shafts(&m_progress, "hsa91 shafts", np, "polygons");
  for (std::size_t a = 0; a < np; ++a, shafts.advance())
    for (std::size_t b = 0; b < np; ++b) {
      if (a == b) continue;
      if (!can_exchange(m_scene, static_cast<int>(a), static_cast<int>(b))) {
        if (a < b) ++m_stats.pairs_facing_away;
        continue;
      }
      bool occludable;
      long reverse = pair_key(static_cast<int>(b), static_cast<int>(a));
      if (m_pair_occludable.count(reverse)) occludable = m_pair_occludable[reverse];
      else {
        occludable = !m_o.shaft_culling || m_shafts.may_be_occluded(static_cast<int>(a), static_cast<int>(b));
        ++m_stats.pairs_facing;
        ++(occludable ? m_stats.pairs_maybe_occluded : m_stats.pairs_unoccluded);
      }
      m_pair_occludable[pair_key(static_cast<int>(a), static_cast<int>(b))] = occludable;
    }
}

/// Initial links: every root of every receiver to every root of every source it faces.
void Solver::initial_links() {
  const std::size_t np = m_scene.polygons.size();
  PhaseProgress initial(&m_progress, "hsa91 initial links", m_pair_occludable.size(), "polygon pairs");
  for (const auto& [key, occludable] : m_pair_occludable) {
    int a = static_cast<int>(key / static_cast<long>(np)), b = static_cast<int>(key % static_cast<long>(np));
    for (int r : m_roots[static_cast<std::size_t>(a)])
      for (int s : m_roots[static_cast<std::size_t>(b)]) refine(r, s);
    initial.advance();
  }
}

Hsa91Result Solver::run() {
  Hsa91Result out;
  auto t0 = Clock::now();
  auto lap = [&](const std::string& phase) {
    auto now = Clock::now();
    m_stats.timings.emplace_back(phase, std::chrono::duration<double>(now - t0).count());
    t0 = now;
  };
  make_roots();
  m_min_area = m_o.min_area * m_total_area;
  double emitted = 0;
  for (const Element& e : m_elements) emitted += mean(e.emission) * e.area;
  m_b_ref = emitted / m_total_area;
  m_threshold = m_o.eps * m_b_ref;
  for (const Polygon& p : m_scene.polygons) {
    Vec n = {to_real(p.normal.x), to_real(p.normal.y), to_real(p.normal.z)};
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    m_unit_normals.push_back({n[0] / len, n[1] / len, n[2] / len});
  }

  classify_pairs();
  lap("shafts");

  // Initial links: every root of every receiver to every root of every source it faces
  bool any_reflector = false;
  for (const Element& e : m_elements) any_reflector = any_reflector || mean(e.rho) > 0;
  initial_links();
  lap("initial_links");

  // Iterate: gather, push-pull, re-refine with the new radiosity, until nothing changes
  m_bounce = any_reflector;
  if (!any_reflector) m_stats.bounce_reason = "no surface reflects light (every Kd is 0): one gather of direct light";
  for (int it = 1; it <= m_o.max_iterations; ++it) {
    double change = iterate();
    int refined = m_bounce ? rerefine() : 0;
    m_stats.iterations = it;
    m_stats.last_change = change;
    lap("iteration_" + std::to_string(it));
    std::uint64_t links = 0;
    for (const Element& e : m_elements) links += e.links.size();
    if (m_progress) {
      std::ostringstream os;
      os << "hsa91 iteration " << it << ": " << m_elements.size() << " elements, " << links << " links, change " << change
         << (refined ? ", " + std::to_string(refined) + " links refined" : std::string());
      m_progress(os.str());
    }
    if (it == 1 && m_bounce) skip_invisible_bounces();
    if (!m_bounce) break;
    if (refined == 0 && change < m_o.tolerance) break;
  }

  out.mesh = mesh();
  energy(out);
  lap("output_mesh");
  for (const Element& e : m_elements) {
    ++m_stats.elements;
    m_stats.leaves += e.leaf();
    m_stats.links += e.links.size();
  }
  m_stats.bounces_simulated = m_bounce;
  if (m_bounce) m_stats.bounce_reason = "surfaces reflect light (Kd > 0): gathered to convergence";

  // What was simulated and what was skipped, and why
  out.effects.push_back({"transfers between polygons facing each other", true, m_stats.pairs_facing, "both fronts see each other"});
  out.effects.push_back({"transfers between polygons facing away", false, m_stats.pairs_facing_away,
                         "exact plane test: no point of one is in front of the other"});
  out.effects.push_back({"visibility rays", true, m_stats.pairs_maybe_occluded, "exact shaft test: a polygon meets the pair's convex hull"});
  out.effects.push_back({"visibility rays", false, m_stats.pairs_unoccluded, "exact shaft test: nothing can block the pair"});
  out.effects.push_back({"interreflection", m_bounce, static_cast<std::uint64_t>(m_stats.iterations), m_stats.bounce_reason});
  out.stats = m_stats;
  return out;
}

} // namespace

Hsa91Result solve_hsa91(const Scene& scene, const Hsa91Options& o, const Progress& progress) {
  if (!(o.eps > 0)) throw std::invalid_argument("--eps must be positive");
  if (!(o.min_area > 0 && o.min_area < 1)) throw std::invalid_argument("--min-area must lie in (0, 1)");
  if (o.rays_per_link < 1) throw std::invalid_argument("--rays must be at least 1");
  if (!(o.tolerance > 0)) throw std::invalid_argument("--tolerance must be positive");
  if (o.max_iterations < 1) throw std::invalid_argument("--max-iterations must be at least 1");
  if (o.threads < 1) throw std::invalid_argument("--threads must be at least 1");
  Solver solver(scene, o, progress);
  return solver.run();
}

} // namespace penumbra

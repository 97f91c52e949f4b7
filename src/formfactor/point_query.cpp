#include "penumbra/formfactor/point_query.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/formfactor/internal/contour_impl.hpp"
#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/skeleton/skeleton.hpp"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace penumbra {

std::optional<FormFactorMethod> FormFactorMethod::parse(std::string_view text) {
  using Kind = FormFactorMethod::Kind;
  if (text == "exact") return FormFactorMethod{Kind::exact, 0};
  if (text == "skeleton") return FormFactorMethod{Kind::skeleton, 0};
  if (text == "unoccluded") return FormFactorMethod{Kind::unoccluded, 0};
  if (text == "update") return FormFactorMethod{Kind::update, 0};
  constexpr std::string_view prefix = "rays:";
  if (text.substr(0, prefix.size()) != prefix) return std::nullopt;
  std::string_view digits = text.substr(prefix.size());
  int n = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size() || n < 1 || n > 100000000) return std::nullopt;
  return FormFactorMethod{Kind::rays, n};
}

std::string FormFactorMethod::name() const {
  switch (kind) {
  case Kind::exact: return "exact";
  case Kind::skeleton: return "skeleton";
  case Kind::unoccluded: return "unoccluded";
  case Kind::update: return "update";
  case Kind::rays: return "rays:" + std::to_string(rays);
  }
  return "?";
}

FormFactorQueries::FormFactorQueries(const Scene& scene) : m_scene(&scene), m_viewer(scene) {}
FormFactorQueries::~FormFactorQueries() = default;

PointViewer& FormFactorQueries::point_viewer() const {
  if (!m_skeleton) m_skeleton = std::make_unique<Skeleton>(*m_scene);
  return m_skeleton->point_viewer();
}

std::vector<VisibleRegion> FormFactorQueries::skeleton_regions(int source_number, const Point_3& p) const {
  PointViewer& viewer = point_viewer();
  PointView view = viewer.view(p);
  std::vector<VisibleRegion> out;
  for (int part : parts_of(source_number)) out.push_back(viewer.visible_region(view, part));
  return out;
}

std::vector<int> FormFactorQueries::parts_of(int number) const {
  std::vector<int> parts;
  for (std::size_t i = 0; i < m_scene->polygons.size(); ++i)
    if (m_scene->polygons[i].number == number) parts.push_back(static_cast<int>(i));
  return parts;
}

std::vector<VisibleRegion> FormFactorQueries::regions(int source_number, const Point_3& p) const {
  std::vector<VisibleRegion> out;
  for (int part : parts_of(source_number)) out.push_back(m_viewer.visible_region(part, p));
  return out;
}

std::vector<int> FormFactorQueries::polygons_containing(const Point_3& p) const {
  return penumbra::polygons_containing(*m_scene, p);
}

std::vector<UpdatedView> FormFactorQueries::updated_regions(int source_number, const Point_3& p, int receiver) const {
  if (!m_shafts) m_shafts = std::make_unique<ShaftCuller>(*m_scene);
  auto receiver_element = [&] { return receiver >= 0 ? Element::whole(*m_scene, receiver) : Element::point(p); };
  std::vector<UpdatedView> out;
  for (int part : parts_of(source_number)) {
    Element source = Element::whole(*m_scene, part);
    if (receiver < 0) { // p alone: its own list, not kept
      std::vector<int> list = m_shafts->blocker_list(source, receiver_element());
      out.push_back({m_viewer.visible_region(source, p, list), list});
      continue;
    }
    auto [it, fresh] = m_lists.try_emplace({part, receiver});
    if (fresh) it->second = m_shafts->blocker_list(source, receiver_element());
    out.push_back({m_viewer.visible_region(source, p, it->second), it->second});
  }
  return out;
}

StoredContour store_contour(const VisibleRegion& view) {
  std::vector<std::vector<Vec3>> loops;
  for (const std::vector<RegionVertex>& loop : view.loops) {
    std::vector<Vec3> r;
    for (const RegionVertex& v : loop) {
      Vector_3 d = v.point - view.viewpoint; // exact, rounded once
      r.push_back({to_real(d.x), to_real(d.y), to_real(d.z)});
    }
    loops.push_back(std::move(r));
  }
  return StoredContour(std::move(loops), !view.loops.empty());
}

StoredContour store_limit_contour(const VisibleRegion& limit, const Vector_3& source_normal, const Vector_3& n,
                                  const Vector_3& u) {
  if (limit.loops.empty()) return StoredContour({}, false);
  std::vector<std::vector<Point_3>> loops = limit.point_loops();
  internal::PreparedContour prepared;
  internal::prepare_limit_contour(loops[0][0], source_normal, loops, limit.viewpoint, n, u, prepared);
  if (prepared.position == PointPosition::in_front) return store_contour(limit);
  if (!prepared.limit_directions) return StoredContour({}, false);
  std::vector<std::vector<Vec3>> directions;
  for (std::size_t l = 0; l < prepared.loop_count; ++l) {
    std::vector<Vec3> r;
    for (const Vector_3& d : prepared.loops[l]) r.push_back({to_real(d.x), to_real(d.y), to_real(d.z)});
    directions.push_back(std::move(r));
  }
  return StoredContour::preclipped(std::move(directions));
}

namespace {

/// The update method's value and counts: each part's view from its complete blocker list, its
/// contour stored in double, the sum; position, clipping and tags decided exactly by the contour
/// formula's own preparation (as the other methods decide them).
void evaluate_update(const FormFactorQueries& q, const Scene& scene, int source_number, const ReceiverPoint& at,
                     PointFormFactor& out) {
  std::vector<int> holders = q.polygons_containing(at.p);
  Vec3 n{to_real(at.n.x), to_real(at.n.y), to_real(at.n.z)};
  internal::PreparedContour prepared;
  for (const UpdatedView& u : q.updated_regions(source_number, at.p, holders.empty() ? -1 : holders[0])) {
    const VisibleRegion& view = u.region;
    out.blocker_list += u.blocker_list.size();
    out.blockers += view.blockers;
    out.region_vertices += view.vertex_count();
    std::array<int, 4> kinds = view.kind_counts();
    for (std::size_t i = 0; i < kinds.size(); ++i) out.vertex_kinds[i] += kinds[i];
    for (Degeneracy d : DegeneracyCounts::all()) out.degeneracies.add(d, view.degeneracies()[d]);
    const Polygon& poly = scene.polygons[static_cast<std::size_t>(view.source)];
    std::vector<std::vector<Point_3>> loops = view.point_loops();
    internal::prepare_contour(scene.vertices[static_cast<std::size_t>(poly.vertices[0])], poly.normal, loops, at.p, at.n,
                              prepared);
    out.value.position = prepared.position; // the last part's, as evaluate() sums parts
    out.value.clipped = out.value.clipped || prepared.clipped;
    for (Degeneracy d : prepared.tags.list()) out.value.tags.add(d);
    out.value.value += store_contour(view).form_factor(n);
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", out.value.value);
  out.value.text = buf;
  out.value.tags.count_into(out.degeneracies);
}

} // namespace

PointFormFactor FormFactorQueries::evaluate(int source_number, const ReceiverPoint& at, const FormFactorMethod& method,
                                            Precision precision, std::uint64_t seed) const {
  std::vector<int> parts = parts_of(source_number);
  if (parts.empty()) throw std::invalid_argument("no polygon numbered " + std::to_string(source_number));
  if (at.n.is_zero()) throw std::invalid_argument("the receiver's normal is zero");

  PointFormFactor out;
  auto start = std::chrono::steady_clock::now();
  if (method.kind == FormFactorMethod::Kind::update) {
    if (!precision.is_double()) throw std::invalid_argument("the update method evaluates in double only");
    evaluate_update(*this, *m_scene, source_number, at, out);
  } else if (method.kind == FormFactorMethod::Kind::rays) {
    // Shadow rays, summed over the source's parts
    if (!m_rays) m_rays = std::make_unique<RayCaster>(*m_scene);
    for (std::size_t k = 0; k < parts.size(); ++k) {
      RayEstimate e = m_rays->estimate(parts[k], at.p, at.n, method.rays, seed + k);
      out.value.value += e.value;
      out.rays += e.rays;
      out.blocked += e.blocked;
    }
  } else {
    // The contour formula over each part's visible region (or the whole part)
    std::optional<PointView> skeleton_view;
    if (method.kind == FormFactorMethod::Kind::skeleton) skeleton_view = point_viewer().view(at.p);
    for (int part : parts) {
      const Polygon& poly = m_scene->polygons[static_cast<std::size_t>(part)];
      Region3 region;
      region.plane_point = m_scene->vertices[static_cast<std::size_t>(poly.vertices[0])];
      region.normal = poly.normal;
      if (method.kind == FormFactorMethod::Kind::exact || method.kind == FormFactorMethod::Kind::skeleton) {
        VisibleRegion view = skeleton_view ? point_viewer().visible_region(*skeleton_view, part)
                                           : m_viewer.visible_region(part, at.p);
        if (skeleton_view) {
          auto it = skeleton_view->arcs_of.find(part);
          if (it != skeleton_view->arcs_of.end()) out.arcs += it->second.size();
        }
        region.loops = view.point_loops();
        out.region_vertices += view.vertex_count();
        std::array<int, 4> kinds = view.kind_counts();
        for (std::size_t i = 0; i < kinds.size(); ++i) out.vertex_kinds[i] += kinds[i];
        out.blockers += view.blockers;
        for (Degeneracy d : DegeneracyCounts::all()) out.degeneracies.add(d, view.degeneracies()[d]);
      } else {
        region = whole_polygon(*m_scene, poly);
      }
      FormFactorValue v = form_factor(region, at.p, at.n, precision);
      if (parts.size() == 1) {
        out.value = v;
      } else {
        out.value.value += v.value;
        out.value.difference_from_double += v.difference_from_double;
        out.value.clipped = out.value.clipped || v.clipped;
        for (Degeneracy d : v.tags.list()) out.value.tags.add(d);
        out.value.position = v.position;
      }
    }
    if (parts.size() > 1) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", out.value.value);
      out.value.text = buf;
    }
    out.value.tags.count_into(out.degeneracies);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

} // namespace penumbra

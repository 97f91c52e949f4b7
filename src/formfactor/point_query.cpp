#include "penumbra/formfactor/point_query.hpp"

#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/skeleton/point_view.hpp"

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
  case Kind::rays: return "rays:" + std::to_string(rays);
  }
  return "?";
}

struct FormFactorQueries::Skeleton {
  Adjacency adjacency;
  std::unique_ptr<SkeletonScene> scene;
  std::unique_ptr<PointViewer> viewer;
};

FormFactorQueries::FormFactorQueries(const Scene& scene) : m_scene(&scene), m_viewer(scene) {}
FormFactorQueries::~FormFactorQueries() = default;

const FormFactorQueries::Skeleton& FormFactorQueries::skeleton() const {
  if (!m_skeleton) {
    auto s = std::make_unique<Skeleton>();
    s->adjacency = Adjacency::build(*m_scene);
    s->scene = std::make_unique<SkeletonScene>(*m_scene, s->adjacency);
    s->viewer = std::make_unique<PointViewer>(*s->scene);
    m_skeleton = std::move(s);
  }
  return *m_skeleton;
}

std::vector<VisibleRegion> FormFactorQueries::skeleton_regions(int source_number, const Point_3& p) const {
  const Skeleton& sk = skeleton();
  PointView view = sk.viewer->view(p);
  std::vector<VisibleRegion> out;
  for (int part : parts_of(source_number)) out.push_back(sk.viewer->visible_region(view, part));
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

PointFormFactor FormFactorQueries::evaluate(int source_number, const ReceiverPoint& at, const FormFactorMethod& method,
                                            Precision precision, std::uint64_t seed) const {
  std::vector<int> parts = parts_of(source_number);
  if (parts.empty()) throw std::invalid_argument("no polygon numbered " + std::to_string(source_number));
  if (at.n.is_zero()) throw std::invalid_argument("the receiver's normal is zero");

  PointFormFactor out;
  auto start = std::chrono::steady_clock::now();
  if (method.kind == FormFactorMethod::Kind::rays) {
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
    if (method.kind == FormFactorMethod::Kind::skeleton) skeleton_view = skeleton().viewer->view(at.p);
    for (int part : parts) {
      const Polygon& poly = m_scene->polygons[static_cast<std::size_t>(part)];
      Region3 region;
      region.plane_point = m_scene->vertices[static_cast<std::size_t>(poly.vertices[0])];
      region.normal = poly.normal;
      if (method.kind == FormFactorMethod::Kind::exact || method.kind == FormFactorMethod::Kind::skeleton) {
        VisibleRegion view = skeleton_view ? skeleton().viewer->visible_region(*skeleton_view, part)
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

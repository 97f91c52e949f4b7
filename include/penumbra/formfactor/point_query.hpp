#pragma once
// Point-to-polygon form factor queries, the way `penumbra ff` and `penumbra bench ff` ask them: a
// source polygon (by its number, all parts of a split face together), a receiving point and normal,
// and a method: the exact view plus the contour formula, the unoccluded contour formula, or the
// ray-cast estimate. Ref: paper sec. 4.2.1, Fig. 10; DESIGN.md sec. 5 (`penumbra ff`).

#include "penumbra/exact/point.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/view/visible_region.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra {

struct Scene;
class RayCaster;
class ShaftCuller;
class Skeleton;
class PointViewer;

struct FormFactorMethod {
  enum class Kind {
    exact,      ///< exact visible region (view module) + contour formula
    skeleton,   ///< the visible region read from the point's Visibility Skeleton arcs (skeleton/point_view.hpp)
    unoccluded, ///< contour formula on the whole source, no visibility
    update,     ///< the solver's path: the view from the complete blocker list of the source and the
                ///< receiver element, then the contour sum cached in double (paper sec. 5.3)
    rays,       ///< Embree shadow rays, jittered stratified samples (`rays:N`)
  };
  Kind kind = Kind::exact;
  int rays = 0; ///< for Kind::rays

  /// "exact", "skeleton", "unoccluded", "update" or "rays:N" with N in [1, 10^8]; nullopt otherwise.
  static std::optional<FormFactorMethod> parse(std::string_view text);
  std::string name() const;
};

/// A receiving point and its normal, exact as parsed.
struct ReceiverPoint {
  Point_3 p;
  Vector_3 n;
};

/// One answered query.
struct PointFormFactor {
  FormFactorValue value;          ///< F at the chosen precision (the sum over the source's parts)
  double seconds = 0;             ///< wall time of this query (view + formula, or rays)
  std::size_t region_vertices = 0; ///< exact, skeleton: vertices of the visible region(s)
  std::array<int, 4> vertex_kinds{}; ///< exact, skeleton: count per RegionVertexKind
  int blockers = 0;               ///< exact: polygons that removed part of the source; skeleton: polygons whose edges bound it
  std::size_t arcs = 0;           ///< skeleton: arcs of the point's view bounding the source
  DegeneracyCounts degeneracies;  ///< region vertices' tags, plus the formula's position tags
  int rays = 0, blocked = 0;      ///< rays: shadow rays cast and found blocked
  std::size_t blocker_list = 0;   ///< update: length of the complete blocker list(s) the view was built from
};

/// A view of one source part computed the solver's way (Kind::update).
struct UpdatedView {
  VisibleRegion region;
  std::vector<int> blocker_list; ///< the complete list of the link (source part, receiver element)
};

/// The contour of a view, cached in double for repeated form factors from its viewpoint (the
/// solver's stored view; Kind::update's last step): R_i = V_i - p formed exactly, rounded once.
StoredContour store_contour(const VisibleRegion& view);

/// The contour of a one-sided limit view (ExactViewer::limit_region at v = limit.viewpoint with
/// direction u), cached in double for the receiver normal n: what limit_form_factor sums. v strictly
/// in front: store_contour(limit). v in the source's plane with u·source_normal > 0: the limit
/// directions, formed exactly (clipped exactly to n·(X - v) >= 0) and rounded once, stored
/// preclipped, so form_factor must be asked with n. Otherwise an empty contour (F = 0).
/// Throws std::invalid_argument for a zero n, source normal or u.
StoredContour store_limit_contour(const VisibleRegion& limit, const Vector_3& source_normal, const Vector_3& n,
                                  const Vector_3& u);

/// Answers queries against one scene. Builds the exact viewer (triangulation, BVH) at once, the
/// skeleton's scene on the first skeleton query and the Embree scene on the first ray query.
class FormFactorQueries {
public:
  explicit FormFactorQueries(const Scene& scene);
  ~FormFactorQueries();

  /// Indices into Scene::polygons of the polygons numbered `number` (several for a split face);
  /// empty if there is none.
  std::vector<int> parts_of(int number) const;

  /// F from the point to the source polygon numbered `source_number`.
  /// Throws std::invalid_argument for an unknown source or a zero normal.
  PointFormFactor evaluate(int source_number, const ReceiverPoint& at, const FormFactorMethod& method,
                           Precision precision = {}, std::uint64_t seed = 0) const;

  /// The exact visible regions of each part from p (what Kind::exact integrates).
  std::vector<VisibleRegion> regions(int source_number, const Point_3& p) const;

  /// The visible regions of each part from p read from the skeleton (what Kind::skeleton integrates).
  std::vector<VisibleRegion> skeleton_regions(int source_number, const Point_3& p) const;

  /// The polygons whose closed region contains p (the receiver elements p may belong to), in
  /// increasing order. Exact.
  std::vector<int> polygons_containing(const Point_3& p) const;

  /// What Kind::update integrates: each part's view from p, built from the complete blocker list of
  /// the part and the receiver polygon `receiver` (one holding p; -1: p alone is the receiver
  /// element). The list of each link is computed once and kept. Any receiver holding p gives the
  /// same regions (the lists are complete for all of it).
  std::vector<UpdatedView> updated_regions(int source_number, const Point_3& p, int receiver) const;

private:
  /// The skeleton's point views, built on the first skeleton query.
  PointViewer& point_viewer() const;
  const Scene* m_scene;
  ExactViewer m_viewer;
  mutable std::unique_ptr<Skeleton> m_skeleton;
  mutable std::unique_ptr<RayCaster> m_rays;
  mutable std::unique_ptr<ShaftCuller> m_shafts;
  mutable std::map<std::pair<int, int>, std::vector<int>> m_lists; ///< (source part, receiver) -> blocker list
};

} // namespace penumbra

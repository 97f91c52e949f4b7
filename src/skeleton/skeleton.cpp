#include "penumbra/skeleton/skeleton.hpp"

#include <chrono>

namespace penumbra {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

Skeleton::Skeleton(const Scene& scene, SkeletonOptions options, std::optional<std::vector<Contact>> contacts)
    : m_scene(&scene), m_options(options), m_adjacency(Adjacency::build(scene)), m_skeleton_scene(scene, m_adjacency),
      m_contacts(std::move(contacts)) {}

Skeleton::~Skeleton() = default;

const SkeletonNodes& Skeleton::nodes() {
  if (!m_nodes) {
    const auto t0 = std::chrono::steady_clock::now();
    NodeFinderOptions finder;
    finder.predicates = m_options.predicates;
    finder.threads = m_options.threads;
    finder.progress = m_options.progress;
    m_nodes = SkeletonNodes::find(m_skeleton_scene, finder);
    m_node_seconds = seconds_since(t0);
  }
  return *m_nodes;
}

const SkeletonArcs& Skeleton::arcs() {
  if (!m_arcs) {
    const SkeletonNodes& n = nodes();
    const auto t0 = std::chrono::steady_clock::now();
    m_arcs = SkeletonArcs::build(m_skeleton_scene, n, m_options.predicates, m_options.threads, m_options.progress);
    m_arc_seconds = seconds_since(t0);
  }
  return *m_arcs;
}

LazyArcs& Skeleton::lazy_arcs() {
  if (!m_lazy) m_lazy = std::make_unique<LazyArcs>(m_skeleton_scene, nodes(), m_options.predicates);
  return *m_lazy;
}

const std::vector<Contact>& Skeleton::contacts() {
  if (!m_contacts) m_contacts = find_contacts(*m_scene);
  return *m_contacts;
}

const VisiblePairs& Skeleton::visible_pairs() {
  if (!m_pairs) m_pairs = VisiblePairs::build(m_skeleton_scene, nodes(), contacts());
  return *m_pairs;
}

PointViewer& Skeleton::point_viewer() {
  if (!m_point_viewer) m_point_viewer = std::make_unique<PointViewer>(m_skeleton_scene, m_options.predicates);
  return *m_point_viewer;
}

EventFinder Skeleton::events(const ExactViewer& viewer) {
  return EventFinder(m_skeleton_scene, nodes(), viewer, contacts());
}

EventFinder Skeleton::events(const ExactViewer& viewer, std::shared_ptr<LazyArcs> arcs) {
  return EventFinder(m_skeleton_scene, nodes(), viewer, contacts(), std::move(arcs));
}

std::shared_ptr<LazyArcs> Skeleton::event_arcs() { return std::make_shared<LazyArcs>(m_skeleton_scene, nodes()); }

} // namespace penumbra

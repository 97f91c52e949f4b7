#include "penumbra/radiosity/tone_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace penumbra {

namespace {

void require_positive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0))
    throw std::invalid_argument(std::string("ToneMap: ") + what + " must be finite and positive");
}

double triangle_area(const SolutionMesh::Vec3& a, const SolutionMesh::Vec3& b, const SolutionMesh::Vec3& c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
}

} // namespace

ToneMap::ToneMap(double world_adaptation_luminance, const ToneMapOptions& options) : m_options(options) {
  require_positive(options.display_max_luminance, "display_max_luminance");
  require_positive(options.luminous_efficacy, "luminous_efficacy");
  require_positive(options.log_floor, "log_floor");
  if (!std::isfinite(world_adaptation_luminance))
    throw std::invalid_argument("ToneMap: world adaptation luminance is not finite");
  m_world_adaptation = std::max(world_adaptation_luminance, options.log_floor);

  // Ward's contrast-based scale factor, normalised by L_dmax (paper sec. 6.1)
  const double l_dmax = options.display_max_luminance;
  const double ratio = (1.219 + std::pow(l_dmax / 2, 0.4)) / (1.219 + std::pow(m_world_adaptation, 0.4));
  m_scale = std::pow(ratio, 2.5) / l_dmax;
}

ToneMap ToneMap::for_solution(const SolutionMesh& mesh, const ToneMapOptions& options) {
  return ToneMap(penumbra::world_adaptation_luminance(mesh, options), options);
}

double ToneMap::luminance(const Rgb& radiance) const {
  const auto& w = rec709_luminance_weights;
  return m_options.luminous_efficacy * (w[0] * radiance[0] + w[1] * radiance[1] + w[2] * radiance[2]);
}

double ToneMap::display_luminance(double world_luminance) const {
  return m_scale * m_options.display_max_luminance * world_luminance;
}

Rgb ToneMap::display_unclamped(const Rgb& radiance) const {
  const double k = m_scale * m_options.luminous_efficacy;
  return {k * radiance[0], k * radiance[1], k * radiance[2]};
}

Rgb ToneMap::display(const Rgb& radiance) const {
  Rgb d = display_unclamped(radiance);
  for (double& c : d) c = c > 0 ? (c < 1 ? c : 1.0) : 0.0; // NaN shows as black
  return d;
}

double world_adaptation_luminance(const SolutionMesh& mesh, const ToneMapOptions& options) {
  if (mesh.radiance.size() != mesh.positions.size())
    throw std::invalid_argument("world_adaptation_luminance: radiance and positions differ in size");
  if (mesh.triangle_emitter.size() != mesh.triangles.size())
    throw std::invalid_argument("world_adaptation_luminance: triangle_emitter and triangles differ in size");
  const ToneMap units(1.0, options); // only its luminance() is used
  const std::size_t n = mesh.positions.size();

  // Area-weighted mean of the log luminance of the non-emitting triangles
  double log_sum = 0, area_sum = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_emitter[t]) continue;
    const std::array<int, 3>& tri = mesh.triangles[t];
    for (int v : tri)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw std::invalid_argument("world_adaptation_luminance: triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(v) + " out of range");
    const auto i0 = static_cast<std::size_t>(tri[0]), i1 = static_cast<std::size_t>(tri[1]),
               i2 = static_cast<std::size_t>(tri[2]);
    const double area = triangle_area(mesh.positions[i0], mesh.positions[i1], mesh.positions[i2]);
    if (!(area > 0)) continue;
    const double l =
        (units.luminance(mesh.radiance[i0]) + units.luminance(mesh.radiance[i1]) + units.luminance(mesh.radiance[i2])) /
        3;
    if (!std::isfinite(l))
      throw std::invalid_argument("world_adaptation_luminance: triangle " + std::to_string(t) +
                                  " has a non-finite vertex radiance");
    log_sum += area * std::log(std::max(l, options.log_floor));
    area_sum += area;
  }
  if (!(area_sum > 0)) return options.log_floor;
  return std::exp(log_sum / area_sum);
}

} // namespace penumbra

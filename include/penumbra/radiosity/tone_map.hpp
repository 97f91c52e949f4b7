#pragma once
// Ward's contrast-based tone mapping [War94]: one scale factor for the whole image, chosen from the
// display's maximum luminance and the world adaptation luminance, so that a dimmer scene looks
// darker (dividing by the maximum would hide that). One implementation for the renderer, the PLY
// colours and the perceptual refinement oracle (ε_percep = 2% of the display range).
// Ref: paper sec. 6.1; G. Ward, "A contrast-based scalefactor for luminance display", Graphics Gems IV (1994).
//
// Units. Scene radiance is radiometric: RGB in W/(m² sr) (DESIGN.md sec. 6; Ke is emitted radiance).
// Ward's formula needs photometric luminance in cd/m² (= lm/(m² sr)). The conversion is
//     L = K · (0.2126 R + 0.7152 G + 0.0722 B)      [cd/m²]
// with the Rec. 709 luminance weights (they sum to 1, so a grey R = G = B = r has L = K r) and the
// luminous efficacy K = 179 lm/W by default: the efficacy of equal-energy white light over the
// visible range, the constant (WHTEFFICACY) of Ward's own Radiance system in which the operator was
// published. (683 lm/W, the peak efficacy at 555 nm, would count every watt as green light and
// overstate the luminance of broadband RGB radiance about 3.8 times.) With it the Cornell box's light,
// Ke = (17, 12, 4), has L ≈ 2236 cd/m², and its walls lie in the tens of cd/m² (indoor lighting).

#include "penumbra/radiosity/solution.hpp"

#include <array>

namespace penumbra {

/// Rec. 709 / sRGB luminance weights of linear RGB (sum 1).
inline constexpr std::array<double, 3> rec709_luminance_weights{0.2126, 0.7152, 0.0722};

struct ToneMapOptions {
  /// Maximum luminance of the display, L_dmax, in cd/m²: 100 cd/m² is the sRGB reference display
  /// (and Ward's typical CRT). A display value 1 (255 in 8 bits) shows this luminance.
  double display_max_luminance = 100;
  /// K in lm/W: multiplies the Rec. 709 luminance of radiometric RGB radiance (W/(m² sr)) to
  /// give cd/m². See the header comment for why 179 and not 683.
  double luminous_efficacy = 179;
  /// Luminances below this (cd/m²) count as this in the log-average, so a black surface (radiance 0,
  /// log = -∞) cannot drive the adaptation luminance to 0. 1e-4 cd/m² is far below what any lit
  /// surface reaches and near the threshold of scotopic vision, so it matters only for surfaces
  /// that are black in the solution; it is also L_wa of a scene with no lit non-emitting surface.
  double log_floor = 1e-4;
};

class ToneMap {
public:
  /// A tone map for a known world adaptation luminance L_wa (cd/m², > 0; values below
  /// options.log_floor are raised to it). Throws std::invalid_argument for a non-finite L_wa or an
  /// option that is not finite and positive.
  explicit ToneMap(double world_adaptation_luminance, const ToneMapOptions& options = {});

  /// The tone map of a solution: L_wa = world_adaptation_luminance(mesh, options).
  static ToneMap for_solution(const SolutionMesh& mesh, const ToneMapOptions& options = {});

  /// World luminance (cd/m²) of linear RGB radiance (W/(m² sr)): K · (0.2126 R + 0.7152 G + 0.0722 B).
  double luminance(const Rgb& radiance) const;

  /// Ward's scale factor, normalised to the display range (paper sec. 6.1):
  ///     sf = (1 / L_dmax) · [ (1.219 + (L_dmax / 2)^0.4) / (1.219 + L_wa^0.4) ]^2.5,
  /// so that a world luminance L_w shows as the display value sf · L_w (1 = L_dmax). Per cd/m².
  double scale_factor() const { return m_scale; }

  /// Luminance the display emits for a world luminance (both cd/m²): L_d = sf · L_dmax · L_w,
  /// Ward's L_d = m · L_w with m = [(1.219 + (L_dmax/2)^0.4) / (1.219 + L_wa^0.4)]^2.5. Not clamped.
  double display_luminance(double world_luminance) const;

  /// Display value of a world luminance: L_d / L_dmax = sf · L_w; 1 is full white. Not clamped,
  /// so the oracle can compare values above the display range; ε_percep = 0.02 in these units.
  double display_value(double world_luminance) const { return m_scale * world_luminance; }

  /// Linear display colour of RGB radiance (W/(m² sr)): each channel sf · K · channel, clamped to
  /// [0, 1]. One factor for all channels (Ward's operator keeps hue); not gamma-encoded (the PNG
  /// and PLY writers apply the sRGB transfer function, encode_srgb in io/png_writer.hpp).
  Rgb display(const Rgb& radiance) const;

  /// The same without clamping: may exceed 1 where the scene is brighter than the display.
  Rgb display_unclamped(const Rgb& radiance) const;

  double world_adaptation_luminance() const { return m_world_adaptation; }
  const ToneMapOptions& options() const { return m_options; }

private:
  ToneMapOptions m_options;
  double m_world_adaptation = 0; ///< L_wa, cd/m²
  double m_scale = 0;            ///< sf, display value per cd/m²
};

/// World adaptation luminance L_wa (cd/m²) of a solution: the area-weighted log-average of the
/// luminance of its non-emitting triangles,
///     L_wa = exp( Σ_t A_t ln max(L_t, floor) / Σ_t A_t ),
/// with L_t the luminance of the mean of triangle t's three vertex radiances, A_t its area, and
/// floor = options.log_floor. Triangles with triangle_emitter set are excluded (paper sec. 6.1: "without
/// primary light sources"), as are triangles of zero area. A mesh without any non-emitting area has
/// L_wa = floor. Throws std::invalid_argument if the mesh's arrays disagree in size, an index is
/// out of range or a non-emitting triangle has a non-finite radiance. Cost: O(triangles).
double world_adaptation_luminance(const SolutionMesh& mesh, const ToneMapOptions& options = {});

} // namespace penumbra

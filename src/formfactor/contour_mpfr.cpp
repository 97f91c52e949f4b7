#include "penumbra/formfactor/contour_mpfr.hpp"

#include "penumbra/formfactor/internal/contour_impl.hpp"

#include <mutex>
#include <stdexcept>

namespace penumbra {

namespace internal {

template <>
struct RealTraits<Mpfr> {
  static Mpfr from_rational(const Rational& q) {
    Mpfr x;
    mpfr_set_q(x.backend().data(), q.get_mpq_t(), MPFR_RNDN);
    return x;
  }
  static Mpfr pi() {
    Mpfr x;
    mpfr_const_pi(x.backend().data(), MPFR_RNDN);
    return x;
  }
};

} // namespace internal

namespace {

std::mutex mpfr_precision_mutex;

/// Precision, in bits, of a number created now with Boost's default precision.
unsigned current_bits() { return static_cast<unsigned>(mpfr_get_prec(Mpfr(0).backend().data())); }

/// Sets Boost's default MPFR precision (kept in decimal digits in Boost 1.74) to the fewest digits
/// that give at least `bits` bits, and restores the previous one on exit.
class ScopedBits {
public:
  explicit ScopedBits(unsigned bits) : m_saved(Mpfr::default_precision()) {
    unsigned digits10 = bits * 301u / 1000u;
    if (digits10 == 0) digits10 = 1;
    Mpfr::default_precision(digits10);
    while (current_bits() < bits) Mpfr::default_precision(++digits10);
  }
  ~ScopedBits() { Mpfr::default_precision(m_saved); }
  ScopedBits(const ScopedBits&) = delete;
  ScopedBits& operator=(const ScopedBits&) = delete;

private:
  unsigned m_saved;
};

} // namespace

MpfrContourResult contour_form_factor_mpfr(const Point_3& plane_point, const Vector_3& source_normal,
                                           std::span<const std::vector<Point_3>> loops, const Point_3& p,
                                           const Vector_3& n, unsigned bits) {
  if (bits < 2) throw std::invalid_argument("contour_form_factor_mpfr: precision below 2 bits");
  internal::PreparedContour prepared;
  internal::prepare_contour(plane_point, source_normal, loops, p, n, prepared);

  MpfrContourResult r;
  r.position = prepared.position;
  r.tags = prepared.tags;
  r.clipped = prepared.clipped;
  const internal::ContourSum<Real> in_double = internal::evaluate_contour<Real>(prepared, n);
  r.double_value = in_double.value;
  r.double_magnitude = in_double.magnitude;

  // Evaluate at the asked precision
  std::lock_guard<std::mutex> lock(mpfr_precision_mutex);
  ScopedBits scoped(bits);
  r.bits = current_bits();
  internal::ContourSum<Mpfr> sum = internal::evaluate_contour<Mpfr>(prepared, n);
  r.value = sum.value;
  r.magnitude = sum.magnitude;
  r.value_as_double = mpfr_get_d(r.value.backend().data(), MPFR_RNDN);
  Mpfr difference = r.value - Mpfr(r.double_value);
  r.difference_from_double = mpfr_get_d(difference.backend().data(), MPFR_RNDN);
  r.text = r.value.str(0, std::ios_base::scientific);
  return r;
}

MpfrContourResult contour_form_factor_mpfr(const Region3& region, const Point_3& p, const Vector_3& n, unsigned bits) {
  return contour_form_factor_mpfr(region.plane_point, region.normal, region.loops, p, n, bits);
}

} // namespace penumbra

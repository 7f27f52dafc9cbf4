// tanh on a packet of doubles (Eigen's SIMD packet type of the build, or a plain double):
// the activation of the deep networks, which std::tanh made half of a forward pass.
#pragma once

#include <Eigen/Core>

namespace pois::gaussian_plugin {

// Every lane runs the same operations whatever its position, so a value's tanh does not
// depend on the other lanes of the packet. Accuracy (tests/plugins/gaussian/
// vector_tanh_test.cpp, against long double tanhl over a dense grid of [-20, 20] and
// random doubles of every magnitude): within 1.5 ulp of the exact value.
//   |x| < 0.625:   x + x z P(z) / Q(z), z = x^2 (Cephes' rational approximation)
//   |x| >= 0.625:  sign(x) (1 - 2 / (e + 1)), e = exp(2 min(|x|, 20)) (Eigen's pexp)
// One division serves both branches. tanh(+-0) = +-0, tiny x give x, |x| >= 19.1 gives
// exactly +-1 (so do +-inf), NaN gives NaN.
template <class Packet>
inline Packet vector_tanh(const Packet& x) {
  using namespace Eigen::internal;
  const Packet zero = pset1<Packet>(0.0), one = pset1<Packet>(1.0);
  const Packet ax = pabs(x);
  const Packet z = pmul(x, x);
  // Small |x|.
  Packet p = pmadd(pset1<Packet>(-9.64399179425052238628e-1), z, pset1<Packet>(-9.92877231001918586564e1));
  p = pmadd(p, z, pset1<Packet>(-1.61468768441708447952e3));
  Packet q = padd(z, pset1<Packet>(1.12811678491632931402e2));
  q = pmadd(q, z, pset1<Packet>(2.23548839060100448583e3));
  q = pmadd(q, z, pset1<Packet>(4.84406305325125486048e3));
  // Large |x| (the select, not pmin, so that no NaN reaches pexp's clamping).
  const Packet capped = pselect(pcmp_lt(ax, pset1<Packet>(20.0)), ax, pset1<Packet>(20.0));
  const Packet e = pexp(pmul(pset1<Packet>(2.0), capped));
  const Packet is_small = pcmp_lt(ax, pset1<Packet>(0.625));
  const Packet ratio =
      pdiv(pselect(is_small, pmul(pmul(x, z), p), pset1<Packet>(2.0)), pselect(is_small, q, padd(e, one)));
  const Packet large = psub(one, ratio);
  Packet r = pselect(is_small, padd(x, ratio), pselect(pcmp_lt(x, zero), pnegate(large), large));
  r = pselect(pcmp_eq(x, zero), x, r);  // keeps the sign of zero
  return pselect(pcmp_eq(x, x), r, x);  // NaN stays NaN
}

}  // namespace pois::gaussian_plugin

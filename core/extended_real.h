#pragma once
//! Internal (not installed): the extended-precision number types behind core/precision.h, for
//! the .cpp files that compute in them. dd_real is QD's double-double (Hida, Li, Bailey,
//! "Library for double-double and quad-double arithmetic", 2007); Mpfr is a minimal owning
//! wrapper of one MPFR number (Fousse, Hanrot, Lefèvre, Pélissier, Zimmermann, "MPFR: a
//! multiple-precision binary floating-point library with correct rounding", 2007) with the
//! operators the templated layout code uses. (The C++ wrapper mpreal is not used: Debian ships
//! it under the GPL, which a BSD-3 library cannot link.) Values are exchanged through public
//! headers as unevaluated sums hi + lo of two doubles (106 bits), see split().
#include <Eigen/Core>
#include <mpfr.h>
#include <qd/dd_real.h>

#include <utility>
#include <vector>

namespace msp::xr {

//! One MPFR number at the thread's working precision (MpfrBits), rounded to nearest.
class Mpfr {
 public:
  static long& working_bits() {
    thread_local long bits = 128;
    return bits;
  }
  Mpfr() { mpfr_init2(v_, working_bits()); mpfr_set_zero(v_, 1); }
  Mpfr(double d) {  // NOLINT: implicit, like double
    mpfr_init2(v_, working_bits());
    mpfr_set_d(v_, d, MPFR_RNDN);
  }
  Mpfr(const Mpfr& o) {
    mpfr_init2(v_, mpfr_get_prec(o.v_));
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  Mpfr& operator=(const Mpfr& o) {
    if (this != &o) mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~Mpfr() { mpfr_clear(v_); }
  double to_double() const { return mpfr_get_d(v_, MPFR_RNDN); }
  friend Mpfr operator+(const Mpfr& a, const Mpfr& b) { return op(mpfr_add, a, b); }
  friend Mpfr operator-(const Mpfr& a, const Mpfr& b) { return op(mpfr_sub, a, b); }
  friend Mpfr operator*(const Mpfr& a, const Mpfr& b) { return op(mpfr_mul, a, b); }
  friend Mpfr operator/(const Mpfr& a, const Mpfr& b) { return op(mpfr_div, a, b); }
  friend Mpfr operator-(const Mpfr& a) {
    Mpfr r;
    mpfr_neg(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  friend bool operator<(const Mpfr& a, const Mpfr& b) { return mpfr_less_p(a.v_, b.v_) != 0; }
  friend bool operator>(const Mpfr& a, const Mpfr& b) { return mpfr_greater_p(a.v_, b.v_) != 0; }
  friend Mpfr sqrt(const Mpfr& a) {
    Mpfr r;
    mpfr_sqrt(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  Mpfr& operator+=(const Mpfr& b) {
    mpfr_add(v_, v_, b.v_, MPFR_RNDN);
    return *this;
  }

 private:
  template <class F>
  static Mpfr op(F f, const Mpfr& a, const Mpfr& b) {
    Mpfr r;
    f(r.v_, a.v_, b.v_, MPFR_RNDN);
    return r;
  }
  mpfr_t v_;
};

//! Sets the working precision of new Mpfr values on this thread for its lifetime.
class MpfrBits {
 public:
  explicit MpfrBits(long bits) : old_(Mpfr::working_bits()) { Mpfr::working_bits() = bits; }
  ~MpfrBits() { Mpfr::working_bits() = old_; }
  MpfrBits(const MpfrBits&) = delete;
  MpfrBits& operator=(const MpfrBits&) = delete;

 private:
  long old_;
};

inline double to_double(long double x) { return static_cast<double>(x); }
inline double to_double(const Mpfr& x) { return x.to_double(); }
// dd_real: QD's own msp-independent to_double(const dd_real&).
using ::to_double;

//! x ≈ hi + lo with hi = x rounded to double and lo = (x − hi) rounded to double.
template <class T>
std::pair<double, double> split(const T& x) {
  const double hi = to_double(x);
  return {hi, to_double(x - T(hi))};
}

//! hi + lo in T (exact for dd_real and for MPFR with ≥ 106 bits).
template <class T>
T join(double hi, double lo) {
  return T(hi) + T(lo);
}

//! A point of the plane in double-double, from / to the hi + lo pair of public headers.
struct DD2 {
  dd_real x, y;
};
inline DD2 dd2(const Eigen::Vector2d& hi, const Eigen::Vector2d& lo) {
  return {dd_real(hi.x()) + lo.x(), dd_real(hi.y()) + lo.y()};
}
inline DD2 operator-(const DD2& a, const DD2& b) { return {a.x - b.x, a.y - b.y}; }
inline DD2 operator+(const DD2& a, const DD2& b) { return {a.x + b.x, a.y + b.y}; }
inline Eigen::Vector2d hi(const DD2& a) { return {to_double(a.x), to_double(a.y)}; }
inline Eigen::Vector2d lo(const DD2& a) { return {to_double(a.x - to_double(a.x)), to_double(a.y - to_double(a.y))}; }

//! A rigid motion p ↦ R p + b with R in double and b in double-double: a translation of the
//! size of the layout keeps the digits of a small chart far from the origin.
struct DdRigid {
  Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  DD2 b{dd_real(0.0), dd_real(0.0)};
};
inline DD2 apply(const DdRigid& m, const DD2& p) {
  return {p.x * m.r(0, 0) + p.y * m.r(0, 1) + m.b.x, p.x * m.r(1, 0) + p.y * m.r(1, 1) + m.b.y};
}
inline DdRigid compose(const DdRigid& a, const DdRigid& b) {  //!< a ∘ b
  DdRigid m;
  m.r = a.r * b.r;
  m.b = apply(a, b.b);
  return m;
}
inline DdRigid inverse(const DdRigid& a) {
  DdRigid m;
  m.r = a.r.transpose();
  const DD2 rb = apply(DdRigid{m.r, DD2{dd_real(0.0), dd_real(0.0)}}, a.b);
  m.b = {-rb.x, -rb.y};
  return m;
}
//! From the homogeneous hi matrix [R b; 0 0 1] and the translation's low part.
inline DdRigid dd_rigid(const Eigen::Matrix3d& m, const Eigen::Vector2d& b_lo) {
  DdRigid r;
  r.r = m.topLeftCorner<2, 2>();
  r.b = dd2(m.topRightCorner<2, 1>(), b_lo);
  return r;
}
inline Eigen::Matrix3d hi_matrix(const DdRigid& m) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
  h.topLeftCorner<2, 2>() = m.r;
  h.topRightCorner<2, 1>() = hi(m.b);
  return h;
}

//! Centroid in double-double.
inline DD2 centroid(const std::vector<DD2>& p) {
  DD2 c{dd_real(0.0), dd_real(0.0)};
  for (const DD2& x : p) c = c + x;
  const double n = static_cast<double>(p.size());
  return {c.x / n, c.y / n};
}
//! p − c rounded to double (a small vector: its digits are all there).
inline std::vector<Eigen::Vector2d> centred(const std::vector<DD2>& p, const DD2& c) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(p.size());
  for (const DD2& x : p) out.push_back(hi(x - c));
  return out;
}

}  // namespace msp::xr

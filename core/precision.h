#pragma once
//! The number-type policy of the atlas computations: which arithmetic a result is computed in,
//! chosen from an estimate of the dynamic range it must resolve. Double where it suffices;
//! double-double (Bailey's QD library, dd_real: 106 significand bits) or MPFR (any number of
//! bits) where double cannot deliver the 1e-9 checks. The library types stay out of this
//! header: they live in the internal header core/extended_real.h, used by the .cpp files that
//! compute in them. The estimate follows the usual forward-error bound of a computation whose
//! coordinates are of size D and whose smallest feature is ℓ: the error relative to ℓ is about
//! c · u · D / ℓ, u the unit roundoff (Higham, "Accuracy and Stability of Numerical
//! Algorithms", 2002, §2.2); Campen, Capouellez, Shen, Zhu, Panozzo, Zorin, "Efficient and
//! robust discrete conformal equivalence with boundaries" (2021), §6, use MPFR the same way
//! where the conformal factor spans hundreds of orders of magnitude.
#include <string>

namespace msp {

enum class Precision {
  double_,        //!< IEEE double (53 bits; chained placements one notch wider, in long double)
  double_double,  //!< QD's dd_real: 106 bits
  mpfr,           //!< MPFR with PrecisionChoice::bits bits
};

//! What the caller asks for: automatic (estimate → choice), or one arithmetic forced.
struct PrecisionPolicy {
  bool automatic = true;
  Precision forced = Precision::double_;  //!< used when !automatic
  int mpfr_bits = 0;                      //!< forced MPFR: bits (0: as the estimate asks, at least 128)
  bool is_valid(std::string* why = nullptr) const;
};

struct PrecisionChoice {
  Precision precision = Precision::double_;
  int bits = 53;  //!< significand bits: 53, 106, or the MPFR precision
  //! Why: the estimate and what it needs, or "forced by the caller".
  std::string reason = "double: not estimated";
};

//! "double", "double-double", "mpfr-<bits>".
std::string to_string(const PrecisionChoice& choice);
const char* to_string(Precision precision);

//! Parses "auto", "double", "double-double", "mpfr" or "mpfr-<bits>" (bits 64..4096).
//! \throw InvalidInput naming the text otherwise.
PrecisionPolicy parse_precision_policy(const std::string& text);

//! Significand bits the result needs: the smallest b with c · 2^(1−b) · dynamic_range ≤ target
//! (2^(1−b) the unit roundoff's bound ε of b bits), c = amplification.
int required_bits(double dynamic_range, double target, double amplification);

//! The arithmetic for a result whose coordinates are dynamic_range times its smallest feature
//! and which must be accurate to target relative to that feature: double if 53 bits suffice,
//! else double-double if 106 do, else MPFR with the required bits rounded up to a multiple of
//! 32 (+ 32 spare). amplification: the error growth of the computation beyond one rounding
//! (chained placements, fits). what names the estimate in the reason, e.g. "layout diameter /
//! smallest edge". A forced policy is returned as asked (MPFR bits 0: the required bits, at
//! least 128), with the estimate in its reason.
PrecisionChoice choose_precision(double dynamic_range, double target, double amplification, const std::string& what,
                                 const PrecisionPolicy& policy = {});

}  // namespace msp

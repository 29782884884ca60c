#pragma once
//! Milnor's Lobachevsky function, the building block of the vertex-scaling energy.

namespace msp {

//! Л(x) = -∫_0^x log|2 sin t| dt = ½ Cl₂(2x) (Milnor 1982; Springborn, Schröder, Pinkall 2008,
//! "Conformal equivalence of triangle meshes", §4). π-periodic and odd; Л(0) = Л(π/2) = 0.
//! Accurate to a few ulp of its maximum (Л(π/6) ≈ 0.5074708) for any finite x.
double lobachevsky(double x);

}  // namespace msp

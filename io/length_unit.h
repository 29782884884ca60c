#pragma once
//! The length unit a model's coordinates are in, for the file formats that record one: STEP
//! (the SI_UNIT / CONVERSION_BASED_UNIT of the representation context), IGES (the global
//! section's unit flag) and glTF, whose coordinates are metres by the specification (glTF 2.0
//! §3.4 "Coordinate system and units"), so a model in mm is written with a node scale of 0.001.
//! msp never converts coordinates: a scan is unitless, the unit says what its numbers mean.
#include <string>

#include "msp/core/errors.h"

namespace msp {

enum class LengthUnit { mm, cm, m, inch };

//! Metres per unit: 0.001, 0.01, 1, 0.0254 (the inch is exactly 25.4 mm).
inline double metres_per_unit(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return 1e-3;
    case LengthUnit::cm: return 1e-2;
    case LengthUnit::m: return 1.0;
    case LengthUnit::inch: return 0.0254;
  }
  return 1.0;
}

//! "mm", "cm", "m", "in": the names of the command line and of the reports.
inline std::string length_unit_name(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return "mm";
    case LengthUnit::cm: return "cm";
    case LengthUnit::m: return "m";
    case LengthUnit::inch: return "in";
  }
  return "mm";
}

//! \throw InvalidInput naming the string if it is not one of length_unit_name's names.
inline LengthUnit parse_length_unit(const std::string& s) {
  for (LengthUnit u : {LengthUnit::mm, LengthUnit::cm, LengthUnit::m, LengthUnit::inch})
    if (s == length_unit_name(u)) return u;
  throw InvalidInput("unknown length unit '" + s + "' (expected mm, cm, m or in)");
}

}  // namespace msp

#pragma once
//! The Teichmüller part of the reports of `msp hyperbolic` and `msp teichmuller`.
#include <nlohmann/json.hpp>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"

namespace msp::cli {

//! genus, coordinates_computed, spectrum_computed, message (why not), length_coordinates
//! [{name, role, word, length}], length_spectrum [lengths with multiplicity], geodesics
//! [{length, multiplicity, word}] (words in the side pairings), systole, systole_word,
//! spectrum_complete, certified_bound, spectrum_message.
nlohmann::json teichmuller_json(const HyperbolicAtlasResult& r);

//! [{name, role, word, loop_word, length, error_estimate (null where not measured)}].
nlohmann::json length_coordinates_json(const TeichmullerCoordinates& c);

}  // namespace msp::cli

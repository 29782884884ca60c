#pragma once
//! JSON pieces shared by `msp hyperbolic` and `msp teichmuller`.
#include <nlohmann/json.hpp>

#include "atlas/hyperbolic_atlas.h"

namespace msp::cli {

nlohmann::json matrix_json(const Eigen::Matrix2d& m);
nlohmann::json matrix3_json(const Eigen::Matrix3d& m);
//! genus, coordinates_computed, spectrum_computed, message (why not), length_coordinates
//! [{name, role, word, length}], length_spectrum [lengths with multiplicity], geodesics
//! [{length, multiplicity, word}] (words in the side pairings), systole, systole_word,
//! spectrum_complete, certified_bound, spectrum_message.
nlohmann::json teichmuller_json(const HyperbolicAtlasResult& r);

}  // namespace msp::cli

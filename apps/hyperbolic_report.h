#pragma once
//! The reports of `msp hyperbolic` and `msp teichmuller` (and of the Python module's
//! hyperbolic_atlas() and teichmuller()), and their options' mapping.
#include <nlohmann/json.hpp>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"

#include <string>

namespace msp {
class Progress;
namespace cli {

//! genus, coordinates_computed, spectrum_computed, message (why not), length_coordinates
//! [{name, role, word, length}], length_spectrum [lengths with multiplicity], geodesics
//! [{length, multiplicity, word}] (words in the side pairings), systole, systole_word,
//! spectrum_complete, certified_bound, spectrum_message.
nlohmann::json teichmuller_json(const HyperbolicAtlasResult& r);

//! [{name, role, word, loop_word, length, error_estimate (null where not measured)}].
nlohmann::json length_coordinates_json(const TeichmullerCoordinates& c);

//! The whole report of `msp hyperbolic`; mesh is the name reported under "mesh".
nlohmann::json hyperbolic_report_json(const std::string& mesh, const HyperbolicAtlasResult& r, double read_seconds);

//! {sl2r, trace, hyperbolic, translation_length, lorentz} of one group element.
nlohmann::json fuchsian_element_json(const FuchsianElement& e);

//! The CLI's options onto HyperbolicAtlasOptions: scheme vertex-scaling | circle-packing, start
//! mesh | delaunay | automatic, the flow's tolerance and iteration budget.
HyperbolicAtlasOptions hyperbolic_atlas_options(const std::string& scheme, const std::string& start, double tolerance,
                                                int max_iterations, Progress* progress);

}  // namespace cli
}  // namespace msp

#include "apps/hyperbolic_report.h"

#include <cmath>

namespace msp::cli {

nlohmann::json length_coordinates_json(const TeichmullerCoordinates& t) {
  nlohmann::json out = nlohmann::json::array();
  for (const LengthCoordinate& c : t.coordinates)
    out.push_back({{"name", c.word.name},
                   {"role", c.word.role},
                   {"word", c.word.word},
                   {"loop_word", c.loop_word},
                   {"length", c.length},
                   {"error_estimate", std::isfinite(c.error_estimate) ? nlohmann::json(c.error_estimate) : nlohmann::json()}});
  return out;
}

nlohmann::json teichmuller_json(const HyperbolicAtlasResult& r) {
  nlohmann::json j;
  j["genus"] = r.genus;
  j["coordinates_computed"] = r.teichmuller_ok;
  j["spectrum_computed"] = r.spectrum_ok;
  j["message"] = r.teichmuller_message;
  j["length_coordinates"] = r.teichmuller_ok ? length_coordinates_json(r.coordinates) : nlohmann::json::array();
  if (r.teichmuller_ok) {
    j["coordinates_relation_residual"] = r.coordinates.relation_residual;
    j["coordinates_max_error_estimate"] = std::isfinite(r.coordinates.max_error_estimate)
                                              ? nlohmann::json(r.coordinates.max_error_estimate)
                                              : nlohmann::json();
  }
  if (!r.spectrum_ok) return j;
  const LengthSpectrum& s = r.spectrum;
  j["length_spectrum"] = s.lengths;
  j["geodesics"] = nlohmann::json::array();
  for (const ClosedGeodesic& g : s.geodesics)
    j["geodesics"].push_back({{"length", g.length},
                              {"multiplicity", g.multiplicity},
                              {"multiplicity_certified", g.multiplicity_certified},
                              {"word", word_to_string(g.word)}});
  j["systole"] = s.systole;
  j["systole_word"] = word_to_string(s.systole_word);
  j["systole_multiplicity"] = s.systole_multiplicity;
  j["spectrum_complete"] = s.ok;
  j["certified_bound"] = s.certified_bound;
  j["spectrum_message"] = s.message;
  return j;
}

}  // namespace msp::cli

#include "msp/atlas/hyperbolic/teichmuller_coordinates.h"

#include "msp/core/stopwatch.h"
#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <cmath>
#include <string>

#include "msp/atlas/hyperbolic/length_spectrum.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

int a_letter(int i) { return 2 * i - 1; }  // i 1-based
int b_letter(int i) { return 2 * i; }

//! A word in a_i = 2i − 1, b_i = 2i (1-based) and c_j = 2g + j written in the cut loops through
//! the canonical generators, freely and cyclically reduced (the trace is a class function).
GroupWord word_in_loops(const GroupWord& word, const CanonicalGenerators& canonical) {
  const int g = static_cast<int>(canonical.a.size());
  GroupWord in_loops;
  for (int x : word) {
    const int y = std::abs(x);
    const GroupWord& part = y > 2 * g ? canonical.c.at(static_cast<std::size_t>(y - 2 * g - 1))
                            : y % 2 == 1 ? canonical.a[static_cast<std::size_t>((y - 1) / 2)]
                                         : canonical.b[static_cast<std::size_t>((y - 1) / 2)];
    in_loops = concatenate(in_loops, x > 0 ? part : inverse_word(part));
  }
  return cyclically_reduce_word(in_loops);
}

double abs_trace(const LoopHolonomyDevelopment& d, const GroupWord& loop_word) {
  return static_cast<double>(std::abs(evaluate_holonomy_word(d.loop, loop_word).trace()));
}

void check_loop_relation(double residual, const TeichmullerCoordinateOptions& options, const std::string& who) {
  if (!(residual <= options.loop_relation_tolerance))
    throw InvalidInput(who + "the cut-disk relation fails by " + format_g(residual) +
                       " in the developed loop holonomies (tolerance " + format_g(options.loop_relation_tolerance) + ")");
}

}  // namespace

std::vector<LengthCoordinateWord> teichmuller_coordinate_words(int genus) {
  if (genus < 2) throw InvalidInput("teichmuller_coordinate_words: genus " + std::to_string(genus) + " < 2");
  std::vector<LengthCoordinateWord> w;
  for (int i = 1; i <= genus; ++i) {
    const std::string s = std::to_string(i);
    w.push_back({"a" + s, "torus", {a_letter(i)}});
    w.push_back({"b" + s, "torus", {b_letter(i)}});
    w.push_back({"a" + s + " b" + s, "torus", {a_letter(i), b_letter(i)}});
  }
  for (int k = 2; k <= genus - 2; ++k) {
    LengthCoordinateWord d{"", "cuff", {}};
    for (int i = 1; i <= k; ++i) {
      d.name += "[a" + std::to_string(i) + ",b" + std::to_string(i) + "]";
      d.word.insert(d.word.end(), {a_letter(i), b_letter(i), -a_letter(i), -b_letter(i)});
    }
    w.push_back(d);
  }
  for (int k = 2; k <= genus; ++k) {
    const std::string p = std::to_string(k - 1), q = std::to_string(k);
    w.push_back({"a" + p + " a" + q, "twist", {a_letter(k - 1), a_letter(k)}});
    if (genus > 2) w.push_back({"b" + p + " b" + q, "twist", {b_letter(k - 1), b_letter(k)}});
  }
  return w;
}

std::vector<LengthCoordinateWord> teichmuller_coordinate_words(int genus, int boundaries) {
  if (boundaries < 1 || 2 - 2 * genus - boundaries >= 0)
    throw InvalidInput("teichmuller_coordinate_words: genus " + std::to_string(genus) + " with " +
                       std::to_string(boundaries) + " boundary curves has no hyperbolic structure with boundary");
  std::vector<LengthCoordinateWord> w;
  const int n = genus + boundaries;
  // hole k (1-based): its word and name
  auto hole = [&](int k) -> std::pair<GroupWord, std::string> {
    if (k <= genus)
      return {{a_letter(k), b_letter(k), -a_letter(k), -b_letter(k)},
              "[a" + std::to_string(k) + ",b" + std::to_string(k) + "]"};
    return {{2 * genus + (k - genus)}, "c" + std::to_string(k - genus)};
  };
  for (int i = 1; i <= genus; ++i) {
    const std::string s = std::to_string(i);
    w.push_back({"a" + s, "torus", {a_letter(i)}});
    w.push_back({"b" + s, "torus", {b_letter(i)}});
    w.push_back({"a" + s + " b" + s, "torus", {a_letter(i), b_letter(i)}});
  }
  for (int j = 1; j <= boundaries; ++j) {
    const auto [word, name] = hole(genus + j);
    w.push_back({name, "boundary", word});
  }
  if (n >= 3) {
    for (int k = 2; k <= n - 2; ++k) {
      LengthCoordinateWord d{"", "cuff", {}};
      for (int i = 1; i <= k; ++i) {
        const auto [word, name] = hole(i);
        d.name += name;
        d.word.insert(d.word.end(), word.begin(), word.end());
      }
      w.push_back(d);
    }
    for (int k = 2; k <= n - 2; ++k) {
      const auto [first, first_name] = hole(k);
      const auto [second, second_name] = hole(k + 1);
      LengthCoordinateWord t{first_name + " " + second_name, "twist", first};
      t.word.insert(t.word.end(), second.begin(), second.end());
      w.push_back(t);
    }
    for (int i = 1; i <= genus; ++i) {
      const auto [next, next_name] = hole(i + 1);
      LengthCoordinateWord t{"a" + std::to_string(i) + " " + next_name, "twist", {a_letter(i)}};
      t.word.insert(t.word.end(), next.begin(), next.end());
      w.push_back(t);
    }
  }
  return w;
}

TeichmullerCoordinates teichmuller_coordinates(const std::vector<Eigen::Matrix2d>& generators,
                                               const TeichmullerCoordinateOptions& options) {
  const SurfaceGroupCheck check = check_surface_group(generators, options.det_tolerance, options.relation_tolerance);
  TeichmullerCoordinates out;
  out.genus = check.genus;
  out.relation_residual = check.relation_residual;
  std::vector<Eigen::Matrix2d> g;
  for (const Eigen::Matrix2d& m : generators) g.push_back(m / std::sqrt(m.determinant()));
  for (const LengthCoordinateWord& w : teichmuller_coordinate_words(out.genus)) {
    LengthCoordinate c;
    c.word = w;
    c.abs_trace = std::abs(evaluate_word(g, w.word).trace());
    if (!(c.abs_trace > 2.0))
      throw InvalidInput("teichmuller_coordinates: the word " + w.name + " has |tr| = " + format_g(c.abs_trace) +
                         " ≤ 2: the generators are not a Fuchsian surface group");
    c.length = translation_length_from_trace(c.abs_trace);
    out.coordinates.push_back(c);
  }
  return out;
}

TeichmullerCoordinates teichmuller_coordinates_from_loops(const LoopHolonomyDevelopment& left,
                                                          const LoopHolonomyDevelopment& right,
                                                          const CanonicalGenerators& canonical,
                                                          const TeichmullerCoordinateOptions& options) {
  const std::string who = "teichmuller_coordinates_from_loops: ";
  if (!canonical.ok) throw InvalidInput(who + "no canonical generators: " + canonical.message);
  if (left.loop.size() != right.loop.size() || left.loop.size() != 2 * canonical.a.size() ||
      canonical.a.size() != canonical.b.size() || canonical.a.size() < 2)
    throw InvalidInput(who + std::to_string(left.loop.size()) + " and " + std::to_string(right.loop.size()) +
                       " loop holonomies for " + std::to_string(canonical.a.size()) + " handles (genus ≥ 2 needed)");
  TeichmullerCoordinates out;
  out.genus = static_cast<int>(canonical.a.size());
  out.relation_residual =
      static_cast<double>(std::max(left.boundary_word_residual, right.boundary_word_residual));
  check_loop_relation(out.relation_residual, options, who);
  for (const LengthCoordinateWord& w : teichmuller_coordinate_words(out.genus)) {
    LengthCoordinate c;
    c.word = w;
    c.loop_word = word_in_loops(w.word, canonical);
    c.abs_trace = abs_trace(left, c.loop_word);
    const double right_trace = abs_trace(right, c.loop_word);
    c.length = translation_length_from_trace(c.abs_trace);
    const double right_length = translation_length_from_trace(right_trace);
    if (!(c.abs_trace > 2.0) || !(right_trace > 2.0))
      throw InvalidInput(who + "the word " + w.name + " has |tr| = " + format_g(c.abs_trace) +
                         " ≤ 2: the holonomies are not a Fuchsian surface group");
    c.error_estimate = std::abs(c.length - right_length);
    out.max_error_estimate = std::max(out.max_error_estimate, c.error_estimate);
    out.coordinates.push_back(c);
  }
  return out;
}

TeichmullerCoordinates bordered_teichmuller_coordinates_from_loops(const LoopHolonomyDevelopment& left,
                                                                   const CanonicalGenerators& canonical,
                                                                   const TeichmullerCoordinateOptions& options) {
  const std::string who = "bordered_teichmuller_coordinates_from_loops: ";
  if (!canonical.ok) throw InvalidInput(who + "no canonical generators: " + canonical.message);
  if (canonical.c.empty()) throw InvalidInput(who + "no boundary curves");
  const int g = static_cast<int>(canonical.a.size()), r = static_cast<int>(canonical.c.size());
  if (left.loop.size() != static_cast<std::size_t>(2 * g + r))
    throw InvalidInput(who + std::to_string(left.loop.size()) + " loop holonomies for " + std::to_string(g) +
                       " handles and " + std::to_string(r) + " boundary curves");
  TeichmullerCoordinates out;
  out.genus = g;
  out.boundaries = r;
  out.relation_residual = static_cast<double>(left.boundary_word_residual);
  check_loop_relation(out.relation_residual, options, who);
  out.max_error_estimate = std::numeric_limits<double>::quiet_NaN();
  for (const LengthCoordinateWord& w : teichmuller_coordinate_words(g, r)) {
    LengthCoordinate c;
    c.word = w;
    c.loop_word = word_in_loops(w.word, canonical);
    c.abs_trace = abs_trace(left, c.loop_word);
    if (!(c.abs_trace > 2.0))
      throw InvalidInput(who + "the word " + w.name + " has |tr| = " + format_g(c.abs_trace) +
                         " ≤ 2: the holonomies are not a Fuchsian group of the surface");
    c.length = translation_length_from_trace(c.abs_trace);
    c.error_estimate = std::numeric_limits<double>::quiet_NaN();
    out.coordinates.push_back(c);
  }
  return out;
}

double coordinate_distance(const TeichmullerCoordinates& a, const TeichmullerCoordinates& b) {
  if (a.genus != b.genus || a.coordinates.size() != b.coordinates.size())
    throw InvalidInput("coordinate_distance: genus " + std::to_string(a.genus) + " vs " + std::to_string(b.genus));
  double d2 = 0.0;
  for (std::size_t i = 0; i < a.coordinates.size(); ++i) {
    const double d = a.coordinates[i].length - b.coordinates[i].length;
    d2 += d * d;
  }
  return std::sqrt(d2);
}

}  // namespace msp

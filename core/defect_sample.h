#pragma once
//! A count of one kind of defect with the first few offending elements, for messages that
//! name elements ("non-manifold edge 12-40 (3 faces)") without storing millions of them.
#include <cstddef>
#include <vector>

namespace msp {

struct DefectSample {
  static constexpr std::size_t max_examples = 5;
  std::size_t count = 0;
  //! Each example identifies one element by indices: a vertex {v}, a face {f}, an edge {a, b},
  //! possibly followed by a number that qualifies it (e.g. the faces on a non-manifold edge).
  std::vector<std::vector<int>> examples;

  void add(std::vector<int> element) {
    if (examples.size() < max_examples) examples.push_back(std::move(element));
    ++count;
  }
  bool empty() const { return count == 0; }
};

}  // namespace msp

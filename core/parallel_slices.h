#pragma once
//! Data-parallel loops over contiguous slices of an index range, with std::thread (no thread pool:
//! the loops it serves run for tens of milliseconds or more, against ~20 µs per thread start).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace msp {

//! How many slices parallel_slices cuts [0, n) into: at most `threads`, each at least
//! `min_per_slice` long (1 when n is small).
inline int slice_count(std::size_t n, int threads, std::size_t min_per_slice) {
  const std::size_t by_size = std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_per_slice));
  return static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, by_size));
}

//! Calls fn(slice, begin, end) for slice_count(n, threads, min_per_slice) contiguous slices of
//! [0, n), each on its own thread (slice 0 on the caller's). The slices are the same for the same
//! arguments, so a caller that reduces per-slice results in slice order is deterministic. The
//! first exception a slice throws is rethrown after all have finished.
template <class Fn>
void parallel_slices(std::size_t n, int threads, std::size_t min_per_slice, Fn&& fn) {
  const int slices = slice_count(n, threads, min_per_slice);
  std::vector<std::exception_ptr> error(static_cast<std::size_t>(slices));
  auto run = [&](int s) {
    try {
      fn(s, n * static_cast<std::size_t>(s) / static_cast<std::size_t>(slices),
         n * static_cast<std::size_t>(s + 1) / static_cast<std::size_t>(slices));
    } catch (...) {
      error[static_cast<std::size_t>(s)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int s = 1; s < slices; ++s) pool.emplace_back(run, s);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : error)
    if (e) std::rethrow_exception(e);
}

}  // namespace msp

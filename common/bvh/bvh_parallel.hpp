// bvh_parallel: the one loop the BVH build runs on several threads.
//
// parallel_for(n, threads, chunk, body) calls body(first, last) on consecutive chunks of [0, n)
// that together cover it exactly once. The chunks are handed out by an atomic counter, so a thread
// that finishes early takes the next chunk (dynamic load balancing); the calling thread works too.
// The bodies must not depend on which thread runs them: then the result is the same for any
// thread count (the build's determinism rests on it).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace ris {

// threads <= 0: all hardware threads.
inline int bvh_thread_count(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

template <typename Body>
void parallel_for(size_t n, int threads, size_t chunk, Body&& body) {
  chunk = std::max<size_t>(chunk, 1);
  const size_t chunks = (n + chunk - 1) / chunk;
  const int workers = static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), chunks));
  if (workers <= 1) {
    if (n > 0) body(size_t(0), n);
    return;
  }
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      body(c * chunk, std::min(n, (c + 1) * chunk));
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(workers - 1));
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace ris

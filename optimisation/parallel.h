#pragma once
// A small deterministic parallel-for over indices (std::thread, no pool).
// body(i) is called exactly once for every i in [0, count); with threads > 1
// the indices are handed out in increasing order to worker threads. Results
// are reproducible for any thread count as long as body(i) writes only to
// slot i of its output and uses no shared mutable state (in particular no
// shared random number generator): nothing else depends on the schedule.
//
// Exceptions: once a body throws, no new indices are started; those already
// running finish; the exception of the LOWEST failing index is rethrown in
// the caller. Because indices are started in increasing order, that index
// is the same for any thread count.
//
// Nested use (a parallel cost inside a parallel population) multiplies the
// thread counts; give the inner loop 1 thread when the outer one is parallel.
#include <cstddef>
#include <functional>

namespace fesarm {

// threads <= 0 means hardware_threads(). threads is capped at count; with one
// thread (or count <= 1) everything runs on the caller's thread.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

// std::thread::hardware_concurrency(), at least 1.
int hardware_threads();

}  // namespace fesarm

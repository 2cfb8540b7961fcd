#pragma once
/// A minimal parallel loop. Work items are independent and write to their own outputs, so the
/// result does not depend on the number of threads.

#include <functional>

namespace reachcast {

/// Most worker threads an option may ask for (options' validate() refuse more).
inline constexpr int kMaxThreads = 1024;

/// Calls `body(item, worker)` for every item in [0, count) on up to `threads` threads
/// (0 = hardware concurrency). `worker` in [0, threads) indexes a per-thread workspace.
/// The first exception thrown by a body is rethrown after all threads have stopped.
/// The helper threads are persistent (started on first use, reused by later calls); a call made
/// while another one runs (concurrently, or nested in a body) starts threads of its own.
void parallel_for(int count, int threads, const std::function<void(int item, int worker)>& body);

/// Number of worker threads `parallel_for` uses for a request of `threads` (0 = hardware).
int resolve_threads(int threads);

}  // namespace reachcast

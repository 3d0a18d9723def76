#pragma once
// parallelFor: splits an index range into one contiguous chunk per worker: the calling thread and
// threadCount() - 1 std::threads started for the call (not a pool: about 25 us a call on 2 cores, and the
// AO makes a few calls an update).

#include <cstdint>
#include <functional>

namespace arlight {

/// Number of worker threads parallelFor uses (>= 1; ARLIGHT_THREADS overrides the hardware count).
int threadCount();

/// Calls body(begin, end) on disjoint chunks covering [0, count), possibly concurrently; blocks until done.
/// Exceptions thrown by body are rethrown (the first one) on the calling thread.
void parallelForChunks(std::int64_t count, const std::function<void(std::int64_t, std::int64_t)>& body,
                       std::int64_t minChunk = 1);

/// Calls body(i) for every i in [0, count), possibly concurrently; blocks until done.
template <class F>
void parallelFor(std::int64_t count, F&& body, std::int64_t minChunk = 1) {
    parallelForChunks(
        count,
        [&](std::int64_t b, std::int64_t e) {
            for (std::int64_t i = b; i < e; ++i) body(i);
        },
        minChunk);
}

}  // namespace arlight

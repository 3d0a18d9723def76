#include "arlight/core/Parallel.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace arlight {

int threadCount() {
    static const int count = [] {
        if (const char* env = std::getenv("ARLIGHT_THREADS")) {
            const int n = std::atoi(env);
            if (n > 0) return n;
        }
        return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    }();
    return count;
}

void parallelForChunks(std::int64_t count, const std::function<void(std::int64_t, std::int64_t)>& body,
                       std::int64_t minChunk) {
    if (count <= 0) return;
    const std::int64_t workers = std::min<std::int64_t>(
        threadCount(), std::max<std::int64_t>(1, count / std::max<std::int64_t>(1, minChunk)));
    if (workers <= 1) {
        body(0, count);
        return;
    }
    // Static split into `workers` contiguous chunks; the calling thread takes the first.
    std::exception_ptr firstError;
    std::mutex errorMutex;
    auto run = [&](std::int64_t w) {
        const std::int64_t b = count * w / workers, e = count * (w + 1) / workers;
        try {
            if (b < e) body(b, e);
        } catch (...) {
            std::lock_guard lock(errorMutex);
            if (!firstError) firstError = std::current_exception();
        }
    };
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(workers - 1));
    for (std::int64_t w = 1; w < workers; ++w) threads.emplace_back(run, w);
    run(0);
    for (auto& t : threads) t.join();
    if (firstError) std::rethrow_exception(firstError);
}

}  // namespace arlight

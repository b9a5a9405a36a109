// The worker pool behind par::forEach and par::reduce where there is no OpenMP but there are threads
// (the threaded browser page: cmake/web.cmake compiles this file with SPHDEMO_WORKER_POOL). One pool
// for the process, started at its first loop: the hardware's threads less the caller's (at most 7).
// A loop's blocks are taken in turn from one counter by the workers and the caller, which all wait
// for the last block before the loop returns; a loop inside a pool loop runs serially.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "sim/parallel/parallel_for.hpp"

namespace sph::par {

namespace {

thread_local bool insidePoolLoop = false;

class Pool {
public:
    Pool() {
        const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
        const unsigned workers = std::min(hw, 8u) - 1;
        for (unsigned k = 0; k < workers; ++k) threads_.emplace_back([this] { work(); });
    }
    void run(std::size_t n, Split split, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& block) {
        const std::size_t parts = threads_.size() + 1;
        const std::size_t chunk = split == Split::Even ? (n + parts - 1) / parts : std::max<std::size_t>(grain, 1);
        if (threads_.empty() || n <= chunk) {
            block(0, n);
            return;
        }
        const std::lock_guard one(runMutex_);  // one loop at a time (the solver's thread is the only caller)
        {
            const std::lock_guard lock(mutex_);
            block_ = &block;
            n_ = n;
            chunk_ = chunk;
            next_ = 0;
            busy_ = threads_.size();
            ++generation_;
        }
        wake_.notify_all();
        take();
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return busy_ == 0; });
        block_ = nullptr;
    }

private:
    /// Runs blocks until none is left.
    void take() {
        insidePoolLoop = true;
        for (;;) {
            const std::size_t c = next_.fetch_add(1);
            const std::size_t b = c * chunk_;
            if (b >= n_) break;
            (*block_)(b, std::min(n_, b + chunk_));
        }
        insidePoolLoop = false;
    }

    void work() {
        std::uint64_t seen = 0;
        for (;;) {
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return generation_ != seen; });
                seen = generation_;
            }
            take();
            {
                const std::lock_guard lock(mutex_);
                --busy_;
            }
            done_.notify_one();
        }
    }

    std::vector<std::thread> threads_;
    std::mutex mutex_, runMutex_;
    std::condition_variable wake_, done_;
    const std::function<void(std::size_t, std::size_t)>* block_ = nullptr;
    std::size_t n_ = 0, chunk_ = 1, busy_ = 0;
    std::atomic<std::size_t> next_{0};
    std::uint64_t generation_ = 0;
};

}  // namespace

void poolFor(std::size_t n, Split split, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& block) {
    if (insidePoolLoop) {
        block(0, n);
        return;
    }
    // Never destroyed: its workers wait for work until the process ends (joining them from a static
    // destructor hung the WASM runtime's exit).
    static Pool& pool = *new Pool;
    pool.run(n, split, grain, block);
}

}  // namespace sph::par

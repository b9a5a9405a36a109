#pragma once
// The solver's parallel loops, behind one small parallel-for of the project's own, so that they run
// wherever the solver does:
//   - with OpenMP (the desktop): an `omp parallel` loop with the schedules the loops' pragmas had;
//   - in the threaded browser page (SPHDEMO_WORKER_POOL, cmake/web.cmake): a pool of std::threads
//     (parallel_pool.cpp), since emscripten has no OpenMP;
//   - else (the single-thread page): serially.
// The contract the loops keep either way: an iteration's result does not depend on which thread runs
// it, and the only reductions are order-free (max, min, integer sums, or), so results are bit-identical
// for any thread count and any backend.
//
// `Split::Even` cuts [0, n) into one equal block per thread (OpenMP's schedule(static)): for loops whose
// iterations cost the same. `Split::Chunks` hands out chunks of `grain` iterations as threads come free
// (schedule(dynamic, grain)): for pair loops, whose cost varies with the neighbours.
//
// Bodies capture by value: [=] (with `this` in a member), and &x for what they must not copy (a
// container, an object that holds one). Each thread runs its own copy of the body, so what it
// captured is the thread's locals, in registers, as OpenMP's outlined regions have their shared
// scalars, instead of loads through the caller's closure that every float store might alias. A body
// that would copy a container does not compile.

#include <algorithm>
#include <cstddef>
#include <functional>
#include <mutex>
#include <type_traits>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace sph::par {

enum class Split { Even, Chunks };

template <class Body>
inline constexpr bool kCopiesNoContainer = std::is_trivially_copyable_v<std::remove_reference_t<Body>>;

#if !defined(_OPENMP) && defined(SPHDEMO_WORKER_POOL)
/// The pool's loop (parallel_pool.cpp): block(begin, end) over blocks of [0, n) on the pool's threads
/// and the caller's; serial when nested inside another pool loop.
void poolFor(std::size_t n, Split split, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& block);
#endif

#if defined(_OPENMP)
/// The loop's schedule, for the `schedule(runtime)` of forEach and reduce: one loop in the source, so
/// that the compiler inlines the body into it (two loops, one per schedule, left the larger bodies
/// out of line: the density pass +10 %).
inline void useSchedule(Split split, std::size_t grain) {
    if (split == Split::Even) omp_set_schedule(omp_sched_static, 0);
    else omp_set_schedule(omp_sched_dynamic, static_cast<int>(std::max<std::size_t>(grain, 1)));
}
#endif

/// body(i) for each i in [0, n), across the threads; serially when `parallel` is false (small loops,
/// where starting the threads costs more than the loop).
template <class Body>
void forEach(std::size_t n, Split split, std::size_t grain, const Body& body, bool parallel = true) {
    static_assert(kCopiesNoContainer<Body>, "a par::forEach body must capture containers by reference");
#if defined(_OPENMP)
    useSchedule(split, grain);
#pragma omp parallel if (parallel)
    {
        Body local = body;
#pragma omp for schedule(runtime)
        for (std::size_t i = 0; i < n; ++i) local(i);
    }
#elif defined(SPHDEMO_WORKER_POOL)
    if (!parallel) {
        for (std::size_t i = 0; i < n; ++i) body(i);
        return;
    }
    poolFor(n, split, grain, [&body](std::size_t b, std::size_t e) {
        Body local = body;
        for (std::size_t i = b; i < e; ++i) local(i);
    });
#else
    (void)split;
    (void)grain;
    (void)parallel;
    for (std::size_t i = 0; i < n; ++i) body(i);
#endif
}

/// An order-free reduction: body(i, acc) for each i in [0, n), each thread folding into its own `T`
/// (from `identity`); the threads' values are then folded with combine(a, b), which must not depend
/// on the order (max, min, integer sums, or).
template <class T, class Body, class Combine>
T reduce(std::size_t n, Split split, std::size_t grain, T identity, const Body& body, Combine combine, bool parallel = true) {
    static_assert(kCopiesNoContainer<Body>, "a par::reduce body must capture containers by reference");
    T result = identity;
#if defined(_OPENMP)
    useSchedule(split, grain);
#pragma omp parallel if (parallel)
    {
        Body local = body;
        T acc = identity;
#pragma omp for schedule(runtime) nowait
        for (std::size_t i = 0; i < n; ++i) local(i, acc);
#pragma omp critical(sph_par_reduce)
        result = combine(result, acc);
    }
#elif defined(SPHDEMO_WORKER_POOL)
    if (!parallel) {
        for (std::size_t i = 0; i < n; ++i) body(i, result);
        return result;
    }
    std::mutex m;
    poolFor(n, split, grain, [&](std::size_t b, std::size_t e) {
        Body local = body;
        T acc = identity;
        for (std::size_t i = b; i < e; ++i) local(i, acc);
        const std::lock_guard lock(m);
        result = combine(result, acc);
    });
#else
    (void)split;
    (void)grain;
    (void)parallel;
    (void)combine;
    for (std::size_t i = 0; i < n; ++i) body(i, result);
#endif
    return result;
}

}  // namespace sph::par

#pragma once
// How the program asks glibc's allocator to hand memory back.
//
// glibc raises its mmap and trim thresholds as the program frees large blocks (up to 32 and 64 MB), so a
// scene's arrays, freed on the solver thread when the next scene loads, stay resident in that thread's
// arena: malloc_trim does not shrink a thread arena, and the next scene's arrays of another size may
// not reuse them. The soak test saw the resident set at home grow by up to 10 MB with the heap in use
// unchanged (issue 27). With fixed thresholds of 1 MB, blocks of a megabyte or more are mapped and
// unmapped on their own, and an arena's free top above a megabyte is trimmed. Measured: splash,
// obstacle_dam and ball_drop headless at the same real-time factor with and without (docs/testing.md).

namespace sph::app {

/// Fixes glibc's mmap and trim thresholds at 1 MB (call once, first thing in main).
void configureAllocator();

}  // namespace sph::app

// The soak's memory sample in the browser (soak.hpp): the WASM heap's size and emscripten's
// allocator (dlmalloc's mallinfo); a page has no libraries or driver mapped into its memory.
#include <emscripten/heap.h>
#include <malloc.h>

#include "app/window/soak.hpp"

namespace sph::app {

MemorySample sampleMemory() {
    const struct mallinfo mi = mallinfo();
    MemorySample m;
    m.resident = emscripten_get_heap_size();
    m.own = m.resident;
    m.allocatorFree = static_cast<std::size_t>(mi.fordblks);
    m.heapInUse = static_cast<std::size_t>(mi.uordblks) + static_cast<std::size_t>(mi.hblkhd);
    m.mappedBlocks = static_cast<std::size_t>(mi.hblkhd);
    m.imgui = imguiMemoryInUse();
    return m;
}

}  // namespace sph::app

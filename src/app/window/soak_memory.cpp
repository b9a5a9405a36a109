// The soak's memory sample on Linux with glibc (soak.hpp): /proc/self/smaps and mallinfo2.
#include <cstdio>
#include <fstream>
#include <string>

#include <malloc.h>

#include "app/window/soak.hpp"

namespace sph::app {

MemorySample sampleMemory() {
    // what the process holds, not what the allocator could give back: freed heap pages go back first
    malloc_trim(0);
    MemorySample m;
    std::ifstream in("/proc/self/smaps");
    bool named = false;  // the current mapping is a file's
    for (std::string line; std::getline(in, line);) {
        std::size_t kb = 0, start = 0, end = 0;
        char perms[5] = {};
        if (std::sscanf(line.c_str(), "%zx-%zx %4s", &start, &end, perms) == 3) {
            // "start-end perms offset dev inode [path]": a path that is not [heap], [stack], ... is a file
            const std::size_t path = line.find_first_of("/[", line.find(' '));
            named = path != std::string::npos && line[path] == '/';
        } else if (std::sscanf(line.c_str(), "Rss: %zu", &kb) == 1) {
            m.resident += 1024 * kb;
            if (named) m.libraries += 1024 * kb;
        } else if (std::sscanf(line.c_str(), "Anonymous: %zu", &kb) == 1 && !named) {
            m.own += 1024 * kb;
        }
    }
    const struct mallinfo2 mi = mallinfo2();
    m.allocatorFree = mi.fordblks;
    m.heapInUse = mi.uordblks + mi.hblkhd;
    m.mappedBlocks = mi.hblkhd;
    return m;
}

}  // namespace sph::app

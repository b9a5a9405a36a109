// The soak's memory sample on Linux with glibc (soak.hpp): /proc/self/smaps and mallinfo2.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <malloc.h>

#include "app/window/soak.hpp"

namespace sph::app {

namespace {

/// What each arena holds in blocks under 1 MB, from malloc_info's XML: per <heap nr="N">, its
/// <system type="current"> less its free chunks (<total type="fast"> and <total type="rest">).
std::string arenaUse() {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* f = open_memstream(&buf, &len);
    if (f == nullptr) return {};
    malloc_info(0, f);
    std::fclose(f);
    const std::string xml(buf, len);
    std::free(buf);
    std::string out;
    for (std::size_t at = xml.find("<heap nr=\""); at != std::string::npos; at = xml.find("<heap nr=\"", at + 1)) {
        const std::string heap = xml.substr(at, xml.find("</heap>", at) - at);
        const auto size = [&](const char* tag) {
            const std::size_t k = heap.find(tag);
            return k == std::string::npos ? 0.0 : std::atof(heap.c_str() + heap.find("size=\"", k) + 6);
        };
        const double used = size("<system type=\"current\"") - size("<total type=\"fast\"") - size("<total type=\"rest\"");
        if (used < 0.05 * 1048576.0) continue;  // an arena a thread made and no longer uses
        char b[48];
        std::snprintf(b, sizeof b, "%s%d: %.1f", out.empty() ? "" : ", ", std::atoi(heap.c_str() + 10), used / 1048576.0);
        out += b;
    }
    return out;
}

}  // namespace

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
    m.imgui = imguiMemoryInUse();
    m.arenas = arenaUse();
    return m;
}

}  // namespace sph::app

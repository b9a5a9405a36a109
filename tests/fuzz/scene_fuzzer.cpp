// libFuzzer entry point over the scene parser and --set overrides (scripts/fuzz builds and runs it).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sph::fuzz::runSceneInput(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}

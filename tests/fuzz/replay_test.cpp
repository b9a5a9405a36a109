// Replays every input the fuzzer kept (tests/fuzz/corpus) and every shipped scene through the same
// path as the fuzzer: each must be accepted or refused with a one-line message, and none may crash.
// (No clang needed: the fuzzer itself runs from scripts/fuzz.)
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "scene_input.hpp"

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryKeptInputIsAcceptedOrRefusedCleanly) {
    std::size_t n = 0;
    for (const fs::path& dir : {fs::path(SPHDEMO_FUZZ_CORPUS), fs::path(SPHDEMO_ASSET_DIR) / "scenes"}) {
        for (const auto& e : fs::recursive_directory_iterator(dir)) {
            if (!e.is_regular_file()) continue;
            std::ifstream in(e.path(), std::ios::binary);
            std::ostringstream ss;
            ss << in.rdbuf();
            SCOPED_TRACE(e.path().string());
            sph::fuzz::runSceneInput(ss.str());
            ++n;
        }
    }
    EXPECT_GT(n, 20u) << "the corpus and the shipped scenes";
}

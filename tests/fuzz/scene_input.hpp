#pragma once
// What the fuzzer feeds the program: a scene file's text, with `#set KEY=VALUE` comment lines taken as
// --set overrides (they are TOML comments, so a corpus file is a scene file too). Shared by the
// libFuzzer target (tests/fuzz/scene_fuzzer.cpp, built by scripts/fuzz with clang) and the ordinary
// test that replays the corpus (tests/fuzz/replay_test.cpp).
#include <string_view>

namespace sph::fuzz {

/// Parses, describes and sets up the scene the input stands for. Returns normally for an accepted
/// input and for a refused one whose message is one non-empty line (SceneError); anything else (another
/// exception, a crash, a sanitizer report, a hang) is a finding. Aborts on a refusal without a proper
/// message, so the fuzzer reports it.
void runSceneInput(std::string_view input);

}  // namespace sph::fuzz

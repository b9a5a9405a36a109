#include "app/runtime/keys.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>

namespace sph::app {

const std::vector<KeyName>& keyTable() {
    static const std::vector<KeyName> keys = {
        {Key::Screenshot, "P", GLFW_KEY_P, false},  {Key::Step, "S", GLFW_KEY_S, false},
        {Key::Reset, "R", GLFW_KEY_R, false},       {Key::Record, "V", GLFW_KEY_V, false},
        {Key::Pause, "space", GLFW_KEY_SPACE, false}, {Key::Panel, "Tab", GLFW_KEY_TAB, false},
        {Key::Quit, "Esc", GLFW_KEY_ESCAPE, false}, {Key::TiltLeft, "Left", GLFW_KEY_LEFT, true},
        {Key::TiltRight, "Right", GLFW_KEY_RIGHT, true}, {Key::TiltUp, "Up", GLFW_KEY_UP, true},
        {Key::TiltDown, "Down", GLFW_KEY_DOWN, true}, {Key::Level, "G", GLFW_KEY_G, true},
        {Key::Shake, "X", GLFW_KEY_X, true},        {Key::NextStage, "N", GLFW_KEY_N, false},
    };
    return keys;
}

std::optional<Key> keyFromName(std::string_view name) {
    for (const KeyName& k : keyTable())
        if (k.name == name) return k.key;
    return std::nullopt;
}

std::optional<Key> keyFromGlfw(int glfwKey) {
    for (const KeyName& k : keyTable())
        if (k.glfwKey == glfwKey) return k.key;
    return std::nullopt;
}

std::string_view keyName(Key k) {
    for (const KeyName& x : keyTable())
        if (x.key == k) return x.name;
    return "";
}

std::string keyNameList(const std::vector<Key>& keys) {
    std::string s;
    for (const KeyName& k : keyTable()) {
        if (!keys.empty() && std::find(keys.begin(), keys.end(), k.key) == keys.end()) continue;
        s += (s.empty() ? "" : ", ") + std::string(k.name);
    }
    return s;
}

const std::vector<Key>& compareKeys() {
    static const std::vector<Key> keys = {Key::Screenshot, Key::Step, Key::Reset, Key::Record, Key::Pause, Key::Quit};
    return keys;
}

}  // namespace sph::app

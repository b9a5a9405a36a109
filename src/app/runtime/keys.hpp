#pragma once
// The window's keys by name: one table for the window's GLFW keys, --press, scripts and the soak test.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sph::app {

enum class Key { Pause, Step, Reset, Screenshot, Record, Panel, Quit, TiltLeft, TiltRight, TiltUp, TiltDown, Level, Shake, NextStage };

struct KeyName {
    Key key;
    std::string_view name;  ///< as --press and scripts write it ("space", "P", "Left", ...)
    int glfwKey;            ///< GLFW_KEY_...
    bool play;              ///< a play key (tilt, level, shake): the same in a headless run (script.hpp: playKey)
};
/// Every key the window knows, in the order the help texts list them.
[[nodiscard]] const std::vector<KeyName>& keyTable();
[[nodiscard]] std::optional<Key> keyFromName(std::string_view name);
[[nodiscard]] std::optional<Key> keyFromGlfw(int glfwKey);
[[nodiscard]] std::string_view keyName(Key k);
/// "P, S, R, V, space, Tab, Esc, Left, Right, Up, Down, G, X, N": for messages.
[[nodiscard]] std::string keyNameList(const std::vector<Key>& keys = {});
/// The keys the compare window takes (both runs see the same input: none of the play keys).
[[nodiscard]] const std::vector<Key>& compareKeys();

}  // namespace sph::app

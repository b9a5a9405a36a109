#pragma once
// What the scene reader's files share (internal to src/sim/scene/): the keys each table may hold, the
// --set aliases, and the typed, range-checked reading of TOML values with messages that name the file
// (or the --set option), the line, the key and the allowed values.
//
// The reader is split by job: reader.cpp (keys, aliases, typed values and their messages),
// overrides.cpp (--set), build.cpp (the file's tables, in order), effect_params.cpp (the registered
// effects' parameters), elements.cpp (obstacles, bodies, emitters, drains, motion), setup.cpp (the
// initial state and its warnings), describe.cpp (what --check prints).

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <toml++/toml.h>

#include "sim/scene/scene.hpp"

namespace sph::scenefile {

/// The keys each table may hold ("" is the file's root): the built-in tables' keys, then the
/// registered effects' tables and keys (effects/effect.hpp). An unknown key is an error listing these.
[[nodiscard]] std::map<std::string, std::vector<std::string>, std::less<>> allowedKeys();
/// --set's short names and the dotted keys they stand for: the lecture's symbols, then the effects'.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> aliases();
/// The tables that hold a list of entries ([[fluid]], [[obstacle]], ...): --set names an entry by index.
[[nodiscard]] bool isListTable(std::string_view key);

[[nodiscard]] std::string join(const std::vector<std::string>& v);
[[nodiscard]] std::string fmt(double v);
[[nodiscard]] std::string fmt(glm::vec3 v);
[[nodiscard]] std::string_view typeName(const toml::node& n);

/// Reads typed, range-checked values and reports problems as "<where>: <key>: <problem>; allowed: ...".
class Reader {
public:
    explicit Reader(std::string label) : label_(std::move(label)) {}
    [[nodiscard]] const std::string& label() const { return label_; }
    /// "file:line", or the --set option that gave the value, or the file.
    [[nodiscard]] std::string where(const toml::node* n) const;
    [[noreturn]] void fail(const toml::node* n, std::string_view key, const std::string& msg) const;

    double number(const toml::table& t, std::string_view prefix, std::string_view key, double def, double lo, double hi,
                  std::string_view unit) const;
    std::int64_t integer(const toml::table& t, std::string_view prefix, std::string_view key, std::int64_t def, std::int64_t lo,
                         std::int64_t hi) const;
    bool boolean(const toml::table& t, std::string_view prefix, std::string_view key, bool def) const;
    std::string string(const toml::table& t, std::string_view prefix, std::string_view key, std::string def) const;
    /// A string that must be one of `choices`.
    std::string choice(const toml::table& t, std::string_view prefix, std::string_view key, const std::string& def,
                       const std::vector<std::string>& choices) const;
    glm::vec3 vec3(const toml::table& t, std::string_view prefix, std::string_view key, glm::vec3 def, float bound,
                   bool required = false) const;
    /// Rejects keys of `t` that the format does not know.
    void checkKeys(const toml::table& t, const std::string& tableKey, std::string_view prefix) const;
    /// root[key] as a table, nullptr if absent.
    const toml::table* table(const toml::table& root, std::string_view key) const;
    static std::string dotted(std::string_view prefix, std::string_view key) {
        return prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
    }

private:
    std::string label_;
};

/// Applies one --set KEY=VALUE to the parsed tree (overrides.cpp).
void applyOverride(toml::table& root, const std::string& arg);
/// [[obstacle]], [[body]], [[emitter]], [[drain]] and [motion] (elements.cpp).
void readElements(const Reader& r, const toml::table& root, Scene& s);
/// The registered effects' parameters from their tables (effect_params.cpp).
void readEffectParams(const Reader& r, const toml::table& root, Scene& s);
/// The whole scene from a parsed file (build.cpp).
[[nodiscard]] Scene buildScene(toml::table& root, const std::string& label, const std::string& defaultName,
                               const std::vector<std::string>& overrides);

}  // namespace sph::scenefile

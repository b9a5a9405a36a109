// --set KEY=VALUE: one scene key overridden on the parsed file before it is read, so an override is
// checked exactly as the file's own value is (its messages name the --set option instead of a line).
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "sim/scene/reading.hpp"

namespace sph::scenefile {

namespace {

/// VALUE as a TOML basic string: quotes and backslashes escaped, and control characters as \uXXXX
/// (TOML allows none in a string; a carriage return from a CRLF file made the quoted form invalid too).
std::string quoteTomlString(const std::string& s) {
    std::string q = "\"";
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            q += '\\';
            q += ch;
        } else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            q += b;
        } else {
            q += ch;
        }
    }
    return q + "\"";
}

/// Entry `index` of the list of tables `part` in `table` (fluid.0, obstacle.1, ...); `what` opens messages.
toml::table* listEntry(toml::table& table, const std::string& part, const std::string& index, const std::string& what) {
    toml::array* blocks = table.get_as<toml::array>(part);
    const std::size_t count = blocks ? blocks->size() : 0;
    char* end = nullptr;
    const long idx = std::strtol(index.c_str(), &end, 10);
    if (index.empty() || *end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= count)
        throw SceneError(what + ": there is no " + (part == "fluid" ? std::string("fluid block") : part) + " '" + index + "'; the scene has " +
                         std::to_string(count) + (count ? " (" + part + ".0 .. " + part + "." + std::to_string(count - 1) + ")" : ""));
    toml::table* entry = (*blocks)[static_cast<std::size_t>(idx)].as_table();
    if (!entry) throw SceneError(what + ": " + part + "." + index + " is not a table");
    return entry;
}

}  // namespace

/// Applies one --set KEY=VALUE to the parsed tree. VALUE is read as TOML (numbers, booleans, arrays,
/// quoted strings); anything that is not valid TOML is taken as a bare string, so kernel=muller works.
void applyOverride(toml::table& root, const std::string& arg) {
    const std::string label = "--set " + arg;
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw SceneError(label + ": expected KEY=VALUE, e.g. --set solver.dt=0.0005 or --set B=1000");
    std::string key = arg.substr(0, eq);
    const std::string value = arg.substr(eq + 1);
    for (const auto& [alias, full] : aliases())
        if (key == alias) key = full;

    toml::table snippet;
    try {
        snippet = toml::parse("v = " + value, label);
    } catch (const toml::parse_error&) {
        try {
            snippet = toml::parse("v = " + quoteTomlString(value), label);
        } catch (const toml::parse_error& e) {  // not even text: bytes that are not UTF-8
            throw SceneError(label + ": the value is neither TOML nor text (" + std::string(e.description()) + ")");
        }
    }

    std::vector<std::string> parts;
    for (std::size_t b = 0;;) {
        const auto d = key.find('.', b);
        parts.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
        if (d == std::string::npos) break;
        b = d + 1;
    }
    const auto keys = allowedKeys();
    std::string aliasList;
    for (const auto& [a, f] : aliases()) aliasList += (aliasList.empty() ? "" : ", ") + a;
    const auto unknown = [&](const std::string& tableKey, const std::string& part) {
        const auto& allowed = keys.at(tableKey);
        throw SceneError(label + ": " + key + ": unknown key '" + part + "'; allowed" +
                         (tableKey.empty() ? "" : " in [" + tableKey + "]") + ": " + join(allowed) +
                         (tableKey.empty() ? " (or an alias: " + aliasList + ")" : ""));
    };

    toml::table* cur = &root;
    std::string tableKey;  // "" for the root, else the allowedKeys() entry of *cur
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        const auto& allowed = keys.at(tableKey);
        if (std::find(allowed.begin(), allowed.end(), part) == allowed.end()) unknown(tableKey, part);
        const bool last = i + 1 == parts.size();
        if (last) {
            cur->insert_or_assign(part, std::move(*snippet.get("v")));
            return;
        }
        if (isListTable(part)) {
            // a list of tables: fluid.0.min, obstacle.1.center, ...
            if (i + 2 >= parts.size())
                throw SceneError(label + ": " + key + ": name an entry and a key, e.g. " + part + ".0." + keys.at(part).front() + "=...");
            cur = listEntry(*cur, part, parts[i + 1], label + ": " + key);
            tableKey = part;
            ++i;
            continue;
        }
        if (!keys.contains(part)) unknown(tableKey, part);
        toml::node* child = cur->get(part);
        if (!child) child = cur->insert_or_assign(part, toml::table{}).first->second.as_table();
        if (!child->is_table()) throw SceneError(label + ": " + key + ": '" + part + "' is not a table");
        cur = child->as_table();
        tableKey = part;
    }
}


}  // namespace sph::scenefile

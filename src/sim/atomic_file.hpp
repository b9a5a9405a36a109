#pragma once
// Output files that appear whole or not at all: written under NAME.part, renamed to NAME when every
// byte is out. A failed write (a full disk, a file-size limit) removes the part file.

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

namespace sph {

/// Opens FILE.part, calls `body` (which returns false if a write failed), closes and renames.
/// Returns "" or "cannot write FILE: <reason>".
[[nodiscard]] std::string writeFileAtomically(const std::filesystem::path& file, const std::function<bool(std::FILE*)>& body);

}  // namespace sph

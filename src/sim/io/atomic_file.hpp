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

/// Writes `bytes` bytes from `data` (which may be null when there are none: an empty vector's data(),
/// which fwrite must not be given); true when all went out.
[[nodiscard]] inline bool writeBytes(std::FILE* f, const void* data, std::size_t bytes) {
    return bytes == 0 || std::fwrite(data, 1, bytes, f) == bytes;
}

/// A file written bit by bit over a run (stats.csv, one row a frame) that appears under its name only
/// when the run closes it: FILE.part until commit() renames it. discard() (and the destructor, if
/// neither was called) removes the part file; a process killed in between leaves FILE.part, never a
/// truncated FILE.
class PartFile {
public:
    PartFile() = default;
    ~PartFile() { discard(); }
    PartFile(const PartFile&) = delete;
    PartFile& operator=(const PartFile&) = delete;
    /// Opens FILE.part for writing; "" or "cannot write FILE: <reason>".
    [[nodiscard]] std::string open(const std::filesystem::path& file);
    [[nodiscard]] std::FILE* get() const { return f_; }
    /// Closes and renames to FILE; "" or the reason (the part file is then removed).
    [[nodiscard]] std::string commit();
    void discard();

private:
    std::FILE* f_ = nullptr;
    std::filesystem::path file_;
};

}  // namespace sph

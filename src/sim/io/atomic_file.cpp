#include "sim/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace sph {

std::string writeFileAtomically(const std::filesystem::path& file, const std::function<bool(std::FILE*)>& body) {
    PartFile f;
    if (std::string err = f.open(file); !err.empty()) return err;
    errno = 0;
    if (!body(f.get())) {
        const int err = errno;
        f.discard();
        return "cannot write " + file.string() + ": " + std::strerror(err ? err : EIO);
    }
    return f.commit();
}

std::string PartFile::open(const std::filesystem::path& file) {
    discard();
    file_ = file;
    const std::filesystem::path tmp = std::filesystem::path(file).concat(".part");
    f_ = std::fopen(tmp.c_str(), "wb");
    return f_ ? "" : "cannot write " + file.string() + ": " + std::strerror(errno);
}

std::string PartFile::commit() {
    if (!f_) return "cannot write " + file_.string() + ": not open";
    const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
    const int err = errno;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    const std::filesystem::path tmp = std::filesystem::path(file_).concat(".part");
    std::error_code ec;
    if (!ok || !closed) {
        std::filesystem::remove(tmp, ec);
        return "cannot write " + file_.string() + ": " + std::strerror(err ? err : (errno ? errno : EIO));
    }
    std::filesystem::rename(tmp, file_, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return "cannot write " + file_.string() + ": " + ec.message();
    }
    return "";
}

void PartFile::discard() {
    if (!f_) return;
    std::fclose(f_);
    f_ = nullptr;
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(file_).concat(".part"), ec);
}

}  // namespace sph

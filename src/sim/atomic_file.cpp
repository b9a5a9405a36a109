#include "sim/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace sph {

std::string writeFileAtomically(const std::filesystem::path& file, const std::function<bool(std::FILE*)>& body) {
    const std::filesystem::path tmp = std::filesystem::path(file).concat(".part");
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return "cannot write " + file.string() + ": " + std::strerror(errno);
    errno = 0;
    bool ok = body(f);
    const int err = errno;
    ok = (std::fclose(f) == 0) && ok;
    std::error_code ec;
    if (!ok) {
        std::filesystem::remove(tmp, ec);
        return "cannot write " + file.string() + ": " + std::strerror(err ? err : (errno ? errno : EIO));
    }
    std::filesystem::rename(tmp, file, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return "cannot write " + file.string() + ": " + ec.message();
    }
    return "";
}

}  // namespace sph

#pragma once
// A headless OpenGL 3.3 core context through EGL, with no display and no window (Mesa's surfaceless
// platform; llvmpipe renders on the CPU). The renderer draws into an OffscreenTarget in it.

#include <memory>
#include <string>

namespace sph::app {

class EglContext {
public:
    /// Creates the context, makes it current on this thread and loads GL with glad. Returns nullptr and
    /// sets `error` to a one-line reason when EGL or GL 3.3 core is not available.
    [[nodiscard]] static std::unique_ptr<EglContext> create(std::string& error);
    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
    [[nodiscard]] std::string describe() const;

private:
    EglContext() = default;
    void* display_ = nullptr;
    void* context_ = nullptr;
};

}  // namespace sph::app

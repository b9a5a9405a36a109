#pragma once
// A test fixture with an EGL context (Mesa's surfaceless platform): skips where there is none, fails
// instead where SPHDEMO_REQUIRE_GL=1 (CI on a machine with Mesa EGL).
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "app/runtime/egl_context.hpp"

namespace sph::test {

class GlTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::string err;
        egl_ = sph::app::EglContext::create(err);
        if (!egl_) {
            const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
            if (require && std::string(require) == "1") FAIL() << "no EGL context: " << err;
            GTEST_SKIP() << "no EGL context on this machine: " << err;
        }
    }
    std::unique_ptr<sph::app::EglContext> egl_;
};

}  // namespace sph::test

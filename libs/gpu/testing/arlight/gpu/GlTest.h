#pragma once
// GlTest: the GoogleTest fixture of every GPU test. One headless GL 4.5 context per test suite (EGL,
// llvmpipe where there is no GPU), and a test fails if GL reported an error while it ran.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "arlight/gpu/Context.h"

namespace arlight::gpu::testing {

class GlTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { context() = HeadlessContext::create(); }
    static void TearDownTestSuite() { context().reset(); }
    void TearDown() override {
        for (const std::string& e : context()->takeDebugErrors()) ADD_FAILURE() << "GL debug error: " << e;
    }
    static std::unique_ptr<HeadlessContext>& context() {
        static std::unique_ptr<HeadlessContext> c;
        return c;
    }
};

}  // namespace arlight::gpu::testing

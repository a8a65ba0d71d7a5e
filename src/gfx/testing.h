// GoogleTest support for GPU tests of any module (tests/gfx, tests/render, ...):
//
//   #include "gfx/testing.h"
//   class MyPass : public meridian::gfx::testing::GpuTest {};
//   TEST_F(MyPass, Works) { auto& c = ctx(); ... }
//
// One context with validation on is made per test suite (device creation with validation costs
// ~0.1 s on lavapipe) and shared by its tests, with the layer's synchronization validation on
// (ContextDesc::synchronizationValidation). Each test fails if the validation layer reported any
// error or warning while it ran, a synchronization hazard (SYNC-HAZARD-*) included; the suite
// fails if destroying the context did. Header-only,
// so meridian_gfx itself does not depend on GoogleTest.
#pragma once

#include "gfx/context.h"

#include <gtest/gtest.h>

#include <string>

namespace meridian::gfx::testing {

// "\n  error: ...\n  warning: ..." for a failure message.
inline std::string formatValidationMessages(const Context& ctx, size_t from = 0) {
    std::string out;
    std::vector<std::string> messages = validationMessages(ctx);
    for (size_t i = from; i < messages.size(); ++i) out += "\n  " + messages[i];
    return out;
}

class GpuTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        ContextDesc desc;
        desc.validation = true;
        desc.synchronizationValidation = true; // hazards fail the test like any other message
        context() = createContext(desc);
    }
    static void TearDownTestSuite() {
        if (!context()) return;
        // Messages from destruction (leaked objects, ...) have no test to fail; report them.
        Context* raw = context().get();
        uint32_t before = validationMessageCount(*raw);
        size_t seen = validationMessages(*raw).size();
        ValidationLog* log = raw->validation.release();
        context().reset();
        uint32_t after = log ? log->errors + log->warnings : 0;
        if (after != before) {
            std::string text;
            for (size_t i = seen; i < log->messages.size(); ++i) text += "\n  " + log->messages[i];
            ADD_FAILURE() << (after - before)
                          << " validation message(s) while destroying the context:" << text;
        }
        delete log;
    }
    void SetUp() override {
        ASSERT_TRUE(context()) << "no Vulkan context (see the suite's setup failure)";
        startCount_ = validationMessageCount(*context());
        startMessages_ = validationMessages(*context()).size();
    }
    void TearDown() override {
        if (!context()) return;
        uint32_t count = validationMessageCount(*context()) - startCount_;
        EXPECT_EQ(count, 0u) << count << " validation message(s) during the test:"
                             << formatValidationMessages(*context(), startMessages_);
    }

    static Context& ctx() { return *context(); }
    static ContextPtr& context() {
        static ContextPtr instance;
        return instance;
    }

  private:
    uint32_t startCount_ = 0;
    size_t startMessages_ = 0;
};

} // namespace meridian::gfx::testing

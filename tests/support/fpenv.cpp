// Linked into every test executable: the tests run in the floating-point mode the tool runs in
// (flush-to-zero and denormals-are-zero on every thread, set by app/main.cpp; core/fpenv.hpp).
#include "core/fpenv.hpp"

namespace {
const bool kFlushing = bd::core::flush_subnormals();
}  // namespace

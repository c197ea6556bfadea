#include "core/fpenv.hpp"

#include <omp.h>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace bd::core {

namespace {
// MXCSR bits: FTZ (bit 15) flushes subnormal results, DAZ (bit 6) reads subnormal inputs as 0.
constexpr unsigned kFtz = 1u << 15, kDaz = 1u << 6;

bool set_on_this_thread() {
#if defined(__SSE2__)
  _mm_setcsr(_mm_getcsr() | kFtz | kDaz);
  return true;
#else
  return false;
#endif
}
}  // namespace

bool flush_subnormals() {
  const bool ok = set_on_this_thread();
#pragma omp parallel num_threads(omp_get_max_threads())
  set_on_this_thread();
  return ok;
}

bool flushing_subnormals() {
#if defined(__SSE2__)
  return (_mm_getcsr() & (kFtz | kDaz)) == (kFtz | kDaz);
#else
  return false;
#endif
}

}  // namespace bd::core

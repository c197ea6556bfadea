// Floating-point environment of the solver threads.
//
// Subnormal numbers (below 2.2e-308 in double, 1.2e-38 in float) are handled by microcode on
// many x86 cores: an arithmetic operation with a subnormal operand or result costs tens to
// hundreds of cycles instead of a few. The Gear predictor-corrector's higher time derivatives
// decay geometrically through the subnormal range for every grain in free flight or at rest,
// and on an Intel Xeon of this project's machines that made the DEM step 2.25x (coupled case) to
// 3.9x (LIGGGHTS chute) slower (docs/dem.md, "Subnormal numbers"). The tool therefore runs with
// flush-to-zero (results that would be subnormal become 0) and denormals-are-zero (subnormal
// inputs read as 0) on every solver thread. Nothing the tool computes is physically meaningful
// at that magnitude: the coupled draft run to 2.5 s gives a byte-identical forces.csv either way.
#pragma once

namespace bd::core {

/// Sets flush-to-zero and denormals-are-zero on the calling thread and on every thread of an
/// OpenMP team of omp_get_max_threads() threads (threads created later by the OpenMP runtime
/// inherit the creating thread's mode). Call once at start-up, before the first solver step.
/// A no-op on targets without such a mode (returns false there).
bool flush_subnormals();

/// True when the calling thread flushes subnormal results to zero.
bool flushing_subnormals();

}  // namespace bd::core

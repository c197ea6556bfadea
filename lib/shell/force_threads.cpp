// Serial or threaded element forces, chosen at run time (Shell::internal_forces on meshes from
// 512 elements with more than one thread; docs/shell.md "Two threads: chosen at run time").
#include <omp.h>

#include <algorithm>

#include "core/log.hpp"
#include "shell/shell.hpp"

namespace bd::shell {

// A probe alternates blocks of kProbeBlock evaluations, serial and threaded, kProbeRounds of
// each (after kWarmBlocks untimed blocks at the first probe: the thread team starts there). A
// block's time runs from the start of its first evaluation to the start of the next block, so
// it holds the work between the evaluations too: a threaded evaluation also costs the caller's
// next serial work (in the coupled sub-cycle, the grain-node contacts), measured 22 Dec on the
// AMD machine: 34.5 us serial against 33.8 us threaded inside the call, but the shell section
// 7.6-7.7 s serial against 8.0-8.1 s threaded in `bench coupled`. The shortest block of each
// mode counts (an interrupt only lengthens one). The faster mode then runs until the next probe:
// 2048 evaluations after the first probe (often taken in the stable-step power iteration, whose
// work between evaluations is not the sub-cycle's), doubling up to kRunCalls (a few seconds of
// the coupled net's sub-cycle), so a change of the machine's state is followed. Where the shell is evaluated rarely (one step per fluid
// step) the blocks are dominated by the other modules and the choice is a coin toss between
// nearly equal costs. The forces are the same in both modes; only the energies' last bits
// follow the mode (a reduction).
namespace {
constexpr long kProbeBlock = 32;
constexpr int kProbeRounds = 3;
constexpr int kWarmBlocks = 2;
constexpr long kRunCalls = 65536;
constexpr long kFirstRunCalls = 2048;  // the run after the first probe; doubled up to kRunCalls
}  // namespace

bool Shell::threaded_forces_next() const {
  ThreadChoice& c = choice_;
  if (c.use >= 0 && c.next_probe > 0) {
    --c.next_probe;
    return c.use == 1;
  }
  const double now = omp_get_wtime();
  if (c.calls > 0) {
    c.block_s += now - c.last_start_s;
    if (c.calls % kProbeBlock == 0) {  // the block of the previous evaluations is complete
      const long block = c.calls / kProbeBlock - 1;
      const long warm = c.probes == 0 ? kWarmBlocks : 0;
      const int m = static_cast<int>(block % 2);
      if (block >= warm && (c.best_s[m] == 0.0 || c.block_s < c.best_s[m])) c.best_s[m] = c.block_s;
      c.block_s = 0.0;
      if (block + 1 == warm + 2 * kProbeRounds) {  // probe complete: choose
        const int use = c.best_s[1] < c.best_s[0] ? 1 : 0;
        const double us_serial = 1e6 * c.best_s[0] / kProbeBlock, us_threaded = 1e6 * c.best_s[1] / kProbeBlock;
        if (c.probes == 0)
          log::info("shell: element forces ", use ? "threaded" : "serial", " (", n_elements(), " elements; ",
                    us_serial, " us serial, ", us_threaded, " us on ", omp_get_max_threads(),
                    " threads per evaluation and the work until the next; probed again after 2048 evaluations, "
                    "doubling to ", kRunCalls, ")");
        else if (use != c.use)
          log::debug("shell: element forces now ", use ? "threaded" : "serial", " (", us_serial, " us serial, ",
                     us_threaded, " us threaded per evaluation and the work until the next)");
        c.use = use;
        ++c.probes;
        c.calls = 0;
        c.best_s[0] = c.best_s[1] = 0.0;
        c.next_probe = std::min(kRunCalls, kFirstRunCalls << std::min(c.probes, 8)) - 1;
        return use == 1;
      }
    }
  }
  c.last_start_s = now;
  const bool threaded = (c.calls / kProbeBlock) % 2 == 1;
  ++c.calls;
  return threaded;
}

}  // namespace bd::shell

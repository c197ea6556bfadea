add_library(bd_lbm
  units.cpp
  lattice.cpp
  bricks.cpp
  boundary.cpp
  fields.cpp
  stream.cpp
  free_surface.cpp
  solver.cpp
  bench.cpp
)
target_link_libraries(bd_lbm PUBLIC bd_core)
# Value-neutral flags the collision kernels need to vectorise (row_kernel.hpp): std::sqrt must
# not set errno, and a division or sqrt under a per-lane select may be computed for every lane.
# Neither changes a result; both are private to this module.
target_compile_options(bd_lbm PRIVATE -fno-math-errno -fno-trapping-math)

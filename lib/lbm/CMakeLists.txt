add_library(bd_lbm
  units.cpp
  lattice.cpp
  stream.cpp
  free_surface.cpp
  solver.cpp
  bench.cpp
)
target_link_libraries(bd_lbm PUBLIC bd_core)

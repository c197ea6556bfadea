# Grain phase: DEM of spheres (SPEC Sec. 2 "Grains", paper Eq. 2.5-2.7). Links only bd_core.
add_library(bd_dem
  material.cpp
  walls.cpp
  neighbor.cpp
  order.cpp
  forces.cpp
  integrator.cpp
  system.cpp
  generate.cpp
  bench.cpp
)
target_link_libraries(bd_dem PUBLIC bd_core)

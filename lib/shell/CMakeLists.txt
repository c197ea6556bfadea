# Barrier: Kirchhoff-Love thin shell on Loop subdivision surfaces (SPEC Sec. 2, paper Eq. 2.8-2.16).
add_library(bd_shell
  loop_basis.cpp
  mesh.cpp
  mechanics.cpp
  shell.cpp
  force_threads.cpp
  tangent.cpp
  implicit.cpp
  bench.cpp
)
target_link_libraries(bd_shell PUBLIC bd_core)
# sqrt without errno: lets the batched element kernel (mechanics.cpp) vectorise its per-lane
# loop (with errno, GCC 12 keeps a scalar branch per sqrt and the loop stays scalar).
target_compile_options(bd_shell PRIVATE -fno-math-errno)

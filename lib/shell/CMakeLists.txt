# Barrier: Kirchhoff-Love thin shell on Loop subdivision surfaces (SPEC Sec. 2, paper Eq. 2.8-2.16).
add_library(bd_shell
  loop_basis.cpp
  mesh.cpp
  mechanics.cpp
  shell.cpp
  tangent.cpp
  implicit.cpp
  bench.cpp
)
target_link_libraries(bd_shell PUBLIC bd_core)

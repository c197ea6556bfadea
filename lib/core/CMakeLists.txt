add_library(bd_core
  error.cpp
  fpenv.cpp
  log.cpp
  progress.cpp
  timer.cpp
)
target_include_directories(bd_core PUBLIC ${BD_SOURCE_DIR}/lib)
target_link_libraries(bd_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(bd_core PUBLIC BD_VERSION="${PROJECT_VERSION}")

# Test layout (STYLE.md habit 10): tests/<label>/<module>/*.cpp, label one of
# unit | verification | regression | long. Each folder becomes one GoogleTest executable
# `test_<label>_<module>` linked to the library target bd_<module>; every test in it carries the
# CTest label. The README test command runs everything except `long`.
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(label unit verification regression long)
  file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*)
  foreach(dir ${module_dirs})
    if(NOT IS_DIRECTORY ${dir})
      continue()
    endif()
    get_filename_component(mod ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(NOT srcs OR NOT TARGET bd_${mod})
      continue()
    endif()
    set(exe test_${label}_${mod})
    # support/fpenv.cpp: every test runs in the floating-point mode of the tool (core/fpenv.hpp).
    add_executable(${exe} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/fpenv.cpp)
    target_link_libraries(${exe} PRIVATE bd_${mod} GTest::gtest_main)
    target_compile_definitions(${exe} PRIVATE
      BD_SOURCE_DIR="${BD_SOURCE_DIR}" BD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
    gtest_discover_tests(${exe} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()

# The CLI itself: shipped scenes validate, exit codes hold (tests/cli/*.sh, label regression).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${t} $<TARGET_FILE:barrierdesign> ${BD_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS regression)
endforeach()

# bd_report: the report model and its writers (HTML via a mustache template, PDF via cairo).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BD_CAIRO_PDF REQUIRED IMPORTED_TARGET cairo-pdf)
find_path(BD_MUSTACHE_INCLUDE kainjow/mustache.hpp REQUIRED)
add_library(bd_report
  model.cpp
  html.cpp
  pdf.cpp
  report.cpp
  sweep.cpp
  convergence.cpp
)
target_link_libraries(bd_report PUBLIC bd_io bd_render PRIVATE PkgConfig::BD_CAIRO_PDF)
target_include_directories(bd_report PRIVATE ${BD_MUSTACHE_INCLUDE})
target_compile_definitions(bd_report PRIVATE BD_TEMPLATE_DIR="${BD_SOURCE_DIR}/templates")

# Cam generation: pitch schedule -> face-cam groove, part geometry, checks, STL/DXF/SVG writers.
# CGAL stays inside src/geometry.cc; dxflib inside src/dxf.cc. Public headers hold plain structs only.
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)

add_library(cyclo_camgen
  src/cam.cc
  src/centreline.cc
  src/checks.cc
  src/contact.cc
  src/dxf.cc
  src/geometry.cc
  src/layout.cc
  src/loads.cc
  src/stl.cc
  src/svg.cc
)
add_library(cyclo::camgen ALIAS cyclo_camgen)
target_include_directories(cyclo_camgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_camgen PUBLIC cyclo::rotor PRIVATE CGAL::CGAL PkgConfig::DXFLIB)

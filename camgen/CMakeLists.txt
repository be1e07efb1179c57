# Cam generation: pitch schedule -> face-cam groove, part geometry, checks, STL/3MF/DXF/SVG writers.
# CGAL stays inside src/geometry.cc; dxflib inside src/dxf.cc; lib3mf inside src/threemf.cc. Public headers hold plain structs only.
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
# lib3mf 1.x (Debian lib3mf-dev). Its pkg-config file also lists -lzip -lz, which only a static link needs (and
# lib3mf-dev does not pull libzip-dev): the shared library brings libzip in itself.
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
add_library(cyclo_lib3mf INTERFACE)
target_include_directories(cyclo_lib3mf SYSTEM INTERFACE ${LIB3MF_INCLUDE_DIR})
target_link_libraries(cyclo_lib3mf INTERFACE ${LIB3MF_LIBRARY})
add_library(cyclo::lib3mf ALIAS cyclo_lib3mf)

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
  src/threemf.cc
)
add_library(cyclo::camgen ALIAS cyclo_camgen)
target_include_directories(cyclo_camgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cyclo_camgen PUBLIC cyclo::rotor PRIVATE CGAL::CGAL PkgConfig::DXFLIB cyclo::lib3mf)

# libgeom: stomach and esophagus geometry, CAD (Gmsh/OpenCASCADE), meshing, surface checks (CGAL)
# and file formats. Gmsh, CGAL, VTK and assimp stay private: the public headers speak Eigen.
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML)

# gisim_core: what all three libraries share (the strict JSON reader, the atomic write path,
# progress on stderr). It depends on Eigen and nlohmann-json only.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(gisim_core STATIC ${CORE_SOURCES})
target_include_directories(gisim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gisim_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

file(GLOB_RECURSE GEOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GEOM_SOURCES EXCLUDE REGEX "/libgeom/core/")
add_library(gisim_geom STATIC ${GEOM_SOURCES})
target_include_directories(gisim_geom PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(gisim_geom
  PUBLIC gisim_core Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE ${GMSH_LIBRARY} CGAL::CGAL assimp::assimp ${VTK_LIBRARIES})

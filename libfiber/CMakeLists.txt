# libfiber: muscle-fiber fields for the gisim meshes (circular by plane projection, longitudinal
# from spline guide curves, esophagus about its axis), activation bands and fiber quality.
# CGAL (AABB trees) and VTK (.vtp glyph files) stay inside the .cpp files: the headers speak Eigen.
find_package(CGAL REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_library(gisim_fiber STATIC
  io/fiber_mesh_file.cpp
  io/fiber_params.cpp
  io/guide_curves_file.cpp
  io/fiber_output.cpp
  geometry/centerline_projector.cpp
  geometry/surface_locator.cpp
  geometry/tet_geometry.cpp
  circular/circular_fibers.cpp
  esophagus/esophagus_fibers.cpp
  longitudinal/guide_curves.cpp
  longitudinal/longitudinal_fibers.cpp
  activation/activation_planes.cpp
  quality/fiber_quality.cpp
  assign/fiber_assign.cpp
)
target_link_libraries(gisim_fiber
  PUBLIC gisim_geom Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE CGAL::CGAL ${VTK_LIBRARIES})

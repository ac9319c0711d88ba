# gisim_solver: multiphase incompressible flow core.
find_package(MPI REQUIRED COMPONENTS C CXX)
# Rendering (render/) draws offscreen through X11: Debian's VTK has neither EGL nor OSMesa.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage FiltersCore
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType)
find_path(HYPRE_INCLUDE_DIR HYPRE_struct_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY NAMES HYPRE REQUIRED)

# Sources by glob: one folder per concern (grid, fluid, levelset, pressure, case, io, run,
# structure, activation, coupling, monitor, analysis, render), each added without touching this list.
file(GLOB_RECURSE SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gisim_solver ${SOLVER_SOURCES})
target_include_directories(gisim_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(gisim_solver PRIVATE ${HYPRE_INCLUDE_DIR})
# gisim_fiber: the structure reads the fiber .vtu with libfiber's reader; gisim_geom: the
# section monitor reads the planes file with libgeom's.
target_link_libraries(gisim_solver
  PUBLIC gisim_fiber gisim_geom Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE ${HYPRE_LIBRARY} MPI::MPI_C MPI::MPI_CXX ${VTK_LIBRARIES})
target_compile_options(gisim_solver PRIVATE -O3)
# The object factories of RenderingOpenGL2 and RenderingFreeType register through VTK's autoinit.
vtk_module_autoinit(TARGETS gisim_solver MODULES ${VTK_LIBRARIES})

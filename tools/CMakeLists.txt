# Thin command-line mains; all the work is in the libraries.
add_executable(stomach-geom stomach_geom.cpp)
target_link_libraries(stomach-geom PRIVATE gisim_geom CLI11::CLI11)
target_compile_definitions(stomach-geom PRIVATE GISIM_DEFAULT_PARAMS="${PROJECT_SOURCE_DIR}/data/stomach.json")

add_executable(fiber-assign fiber_assign.cpp)
target_link_libraries(fiber-assign PRIVATE gisim_fiber CLI11::CLI11)

add_executable(gisim gisim.cpp)
target_link_libraries(gisim PRIVATE gisim_solver CLI11::CLI11)

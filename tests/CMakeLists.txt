# Mirrors the libraries: tests/geom, tests/fiber, tests/solver. Every test binary is named
# test_<library>[_<group>] and its tests carry that name in ctest.
# Test binaries find the tools and data through these definitions.
set(GISIM_TOOLS_DIR ${CMAKE_BINARY_DIR}/tools)
set(GISIM_DATA_DIR ${CMAKE_SOURCE_DIR}/data)
add_subdirectory(geom)
add_subdirectory(fiber)
add_subdirectory(solver)
add_subdirectory(solver/structure)

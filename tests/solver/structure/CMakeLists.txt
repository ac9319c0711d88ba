# Structure, activation and coupling tests: each compares with an outside number
# (finite differences, adjointness, analytic solutions, the paper's Table 2).
foreach(name constitutive activation coupling static ibfe ibfe_tube output monitor distal_volume run bodies checkpoint pylorus_reference)
  add_executable(test_solver_structure_${name} test_${name}.cpp)
  target_link_libraries(test_solver_structure_${name} PRIVATE gisim_solver GTest::gtest_main)
  target_compile_definitions(test_solver_structure_${name} PRIVATE
    GISIM_TOOLS_DIR="${GISIM_TOOLS_DIR}" GISIM_DATA_DIR="${GISIM_DATA_DIR}")
  target_include_directories(test_solver_structure_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Passive OpenMP waiting: busy-waiting threads on the shared 2-core machine slow everyone.
  gtest_discover_tests(test_solver_structure_${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS structure ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()

# Benchmark helper for pipelines/structure.mk (bench-coupling): not a test.
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE gisim_solver)
target_compile_definitions(bench_coupling PRIVATE GISIM_DATA_DIR="${GISIM_DATA_DIR}")

# The output test reads the frame back with VTK's own reader.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
target_link_libraries(test_solver_structure_output PRIVATE ${VTK_LIBRARIES})

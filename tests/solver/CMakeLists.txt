# Solver verification tests (issue 4): small grids, each compares with an outside number.
foreach(name convergence rest_state rayleigh_taylor levelset drop case_io boundaries output peristalsis_report)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.cpp)
    continue()
  endif()
  add_executable(test_solver_${name} test_${name}.cpp)
  target_link_libraries(test_solver_${name} PRIVATE gisim_solver GTest::gtest_main)
  target_compile_definitions(test_solver_${name} PRIVATE
    GISIM_TOOLS_DIR="${GISIM_TOOLS_DIR}" GISIM_DATA_DIR="${GISIM_DATA_DIR}")
  # One thread per test: ctest runs tests side by side, and threads that wait on a
  # descheduled partner are slower than one thread on a loaded machine.
  gtest_discover_tests(test_solver_${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS solver ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# The output test reads the files back with VTK's XML readers, as ParaView does.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)
target_link_libraries(test_solver_output PRIVATE ${VTK_LIBRARIES})

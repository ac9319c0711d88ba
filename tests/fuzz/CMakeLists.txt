# libFuzzer targets, one per reader of untrusted input (GISIM_BUILD_FUZZERS=ON, clang only; the
# top-level CMakeLists.txt then compiles every gisim library with ASan/UBSan and
# -fsanitize=fuzzer-no-link). `make -C pipelines fuzz` builds and runs them all.
set(GISIM_FUZZ_TARGETS
  fuzz_case
  fuzz_geometry_params
  fuzz_planes_file
  fuzz_fiber_json
  fuzz_msh
  fuzz_fiber_mesh
  fuzz_checkpoint
  fuzz_structure_checkpoint)

foreach(target ${GISIM_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

target_link_libraries(fuzz_case PRIVATE gisim_solver)
target_link_libraries(fuzz_geometry_params PRIVATE gisim_geom)
target_link_libraries(fuzz_planes_file PRIVATE gisim_geom)
target_link_libraries(fuzz_fiber_json PRIVATE gisim_fiber)
target_link_libraries(fuzz_msh PRIVATE gisim_geom)
target_link_libraries(fuzz_fiber_mesh PRIVATE gisim_fiber)
target_link_libraries(fuzz_checkpoint PRIVATE gisim_solver)
target_link_libraries(fuzz_structure_checkpoint PRIVATE gisim_solver)

add_custom_target(gisim_fuzzers DEPENDS ${GISIM_FUZZ_TARGETS})

# Benchmarks. Plain executables that print times and ratios against a baseline run in the same
# process (machines are noisy); never run as timed tests. `make bench` runs them.
add_executable(bench_geodesic bench_geodesic.cpp)
target_link_libraries(bench_geodesic PRIVATE nrg::nrg nrg_cgal_oracle)
target_compile_definitions(bench_geodesic PRIVATE NRG_DATA_DIR="${NRG_DATA_DIR}")
set_target_properties(bench_geodesic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
nrg_set_warnings(bench_geodesic)

add_executable(bench_lp bench_lp.cpp)
target_link_libraries(bench_lp PRIVATE nrg::nrg)
target_include_directories(bench_lp PRIVATE ${PROJECT_SOURCE_DIR}/tests/lp)
set_target_properties(bench_lp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
nrg_set_warnings(bench_lp)

add_executable(bench_spectral bench_spectral.cpp)
target_link_libraries(bench_spectral PRIVATE nrg::nrg)
target_compile_definitions(bench_spectral PRIVATE NRG_DATA_DIR="${NRG_DATA_DIR}")
set_target_properties(bench_spectral PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
nrg_set_warnings(bench_spectral)

add_executable(bench_candidates bench_candidates.cpp)
target_link_libraries(bench_candidates PRIVATE nrg::nrg)
target_compile_definitions(bench_candidates PRIVATE NRG_DATA_DIR="${NRG_DATA_DIR}")
set_target_properties(bench_candidates PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
nrg_set_warnings(bench_candidates)

add_executable(bench_detect bench_detect.cpp)
target_link_libraries(bench_detect PRIVATE nrg::nrg)
target_compile_definitions(bench_detect PRIVATE NRG_DATA_DIR="${NRG_DATA_DIR}")
set_target_properties(bench_detect PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
nrg_set_warnings(bench_detect)

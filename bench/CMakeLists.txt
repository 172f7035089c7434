# Benchmarks. Plain executables that print times and ratios against a baseline run in the same
# process (machines are noisy); never run as timed tests. `make bench` runs them.
function(nrg_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE nrg::nrg)
  target_compile_definitions(${name} PRIVATE NRG_DATA_DIR="${NRG_DATA_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  nrg_set_warnings(${name})
endfunction()

nrg_add_bench(bench_geodesic)
target_link_libraries(bench_geodesic PRIVATE nrg_cgal_oracle)
nrg_add_bench(bench_lp)
target_include_directories(bench_lp PRIVATE ${PROJECT_SOURCE_DIR}/tests/lp)
nrg_add_bench(bench_spectral)
nrg_add_bench(bench_candidates)
nrg_add_bench(bench_detect)

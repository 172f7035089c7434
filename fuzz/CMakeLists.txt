# libFuzzer targets, one per reader. ctest runs each for NRG_FUZZ_SECONDS on the seed corpus in
# tests/data/fuzz-seeds/<format>; new inputs go to the build tree, crashes to crashes/<format>/.
set(NRG_FUZZ_SEEDS ${PROJECT_SOURCE_DIR}/tests/data/fuzz-seeds)
foreach(format obj off ply stl)
  string(TOUPPER ${format} FORMAT)
  add_executable(fuzz_${format} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE NRG_FUZZ_FORMAT=${FORMAT})
  target_link_libraries(fuzz_${format} PRIVATE nrg::mesh)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  nrg_set_warnings(fuzz_${format})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${format} ${CMAKE_CURRENT_BINARY_DIR}/crashes/${format})
  add_test(NAME fuzz_${format}
           COMMAND fuzz_${format} -max_total_time=${NRG_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
                   -max_len=8192 -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${format}/
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus/${format} ${NRG_FUZZ_SEEDS}/${format})
  set_tests_properties(fuzz_${format} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()

include(GoogleTest)

# Test helpers shared by the suites.
add_library(nrg_test_support INTERFACE)
target_include_directories(nrg_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nrg_test_support INTERFACE
  NRG_DATA_DIR="${NRG_DATA_DIR}"
  NRG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The end-to-end checks the sanitizer tree does not run. They run in the Release tree, and every
# line of src/ and apps/ they reach is also reached by the tests the sanitizer tree runs (gcov;
# scripts/sanitizer-skip-coverage.py checks it). They are the slowest tests under ASan (503 s of
# its 1,135 test-seconds at e773734): detections at the study's sizes, repeated on other lattices,
# seeds and resolutions. A test joins the list only when that script finds no line it alone reaches.
set(NRG_SANITIZER_SKIPPED_TESTS
  SyntheticStudy.TheTorusIsDetectedAmongDistractorsAtSmallDisplacements
  SyntheticStudy.TheNoisyTorusIsDetectedAfterAutomaticSmoothing
  SyntheticStudy.TheChoiceBetweenPatternsCountsTheValences
  SyntheticStudy.EachPatternIsRefinedOnItsOwnBeforeThePatternsCompete
  DetectStructure.QuadTorusWithDistractors
  DetectStructure.TriTorusWithDistractors
  DetectStructure.GeodesicSphereWithDistractors
  DetectStructure.QuadTorusFromHksSamples
  DetectStructure.TriTorusFromHksSamples
  DetectStructure.TwoComponentsKeepTheirOwnPatterns
  PairwiseGeodesics.MatchTheOracleOnEveryPairWithinTheBound
  HeatKernelDiagonal.MatchesTheDenseReferenceAtSmallAndLargeTimes
  Hks.TruncationErrorAgainstADenseReference
  ShapeCorrespondence.FindsRemeshedCopiesAtOtherResolutions
  ShapeCorrespondence.FindsARemeshedCopy
  ShapeCorrespondence.RecoversAMovedRenumberedCopy
  ShapeCorrespondence.MirrorImageIsNotMatchedFlipped
  Batch.AKilledBatchRunAgainFinishesOnlyWhatIsMissing
  Cli.SamplesFileAndJson
)
set(NRG_TEST_FILTER "*")
if(NRG_SANITIZE)
  list(JOIN NRG_SANITIZER_SKIPPED_TESTS ":" _skipped)
  set(NRG_TEST_FILTER "-${_skipped}")
endif()

function(nrg_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nrg::nrg nrg_test_support GTest::gtest GTest::gtest_main)
  nrg_set_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${NRG_TEST_FILTER}" PROPERTIES TIMEOUT 600)
endfunction()

nrg_add_test_suite(test_mesh
  mesh/edge_graph_distance_test.cpp
  mesh/fuzz_regression_test.cpp
  mesh/geometry_test.cpp
  mesh/mesh_io_test.cpp
  mesh/mesh_test.cpp
  mesh/real_data_test.cpp
  mesh/taubin_smoothing_test.cpp
  mesh/topology_test.cpp
  mesh/validation_test.cpp
  mesh/vertex_list_test.cpp
)

nrg_add_test_suite(test_core core/radix_heap_test.cpp)

# CGAL's geodesics: the oracle of the geodesic tests and benchmarks (test-only).
add_library(nrg_cgal_oracle STATIC geodesic/cgal_geodesic_oracle.cpp)
target_link_libraries(nrg_cgal_oracle PUBLIC nrg::nrg PRIVATE CGAL::CGAL)
target_include_directories(nrg_cgal_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/geodesic)
nrg_set_warnings(nrg_cgal_oracle)

nrg_add_test_suite(test_geodesic
  geodesic/boundary_curve_test.cpp
  geodesic/exact_geodesic_test.cpp
  geodesic/geodesic_batch_test.cpp
  geodesic/pairwise_distance_cache_test.cpp
  geodesic/pairwise_geodesic_test.cpp
)
target_link_libraries(test_geodesic PRIVATE nrg_cgal_oracle)

nrg_add_test_suite(test_lp lp/patch_selection_test.cpp lp/block_selection_test.cpp)

nrg_add_test_suite(test_patch
  patch/candidate_curves_test.cpp
  patch/candidate_patches_test.cpp
  patch/curve_intersection_test.cpp
  patch/loop_regions_test.cpp
  patch/patch_score_test.cpp
  patch/sampled_lattices.cpp
)

nrg_add_test_suite(test_structure structure/detect_structure_test.cpp patch/sampled_lattices.cpp)

nrg_add_test_suite(test_spectral
  spectral/eigenpairs_test.cpp
  spectral/hks_samples_test.cpp
  spectral/hks_test.cpp
  spectral/laplacian_test.cpp
  spectral/sparse_inverse_diagonal_test.cpp
)

nrg_add_test_suite(test_cli cli/cli_test.cpp)
target_compile_definitions(test_cli PRIVATE NRG_CLI="$<TARGET_FILE:nrg_cli>")
add_dependencies(test_cli nrg_cli)

# The viewer page in headless Chromium (viewer/test/viewer_test.mjs). Not in the sanitizer tree:
# it tests the page, and the CLI tests already run nrg view there.
if(NRG_BUILD_VIEWER AND NOT NRG_SANITIZE)
  add_test(NAME viewer_browser
           COMMAND ${NRG_NODE} ${NRG_VIEWER_WORK_DIR}/test/viewer_test.mjs --nrg $<TARGET_FILE:nrg_cli>
                   --work ${PROJECT_BINARY_DIR}/viewer-test --artifacts ${PROJECT_BINARY_DIR}/test-artifacts
                   --data ${NRG_DATA_DIR})
  # COST: ctest starts the costliest tests first; a fresh tree has no timings, and this one would
  # otherwise start last and run alone.
  set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 LABELS viewer TIMEOUT 600 COST 100)
endif()

nrg_add_test_suite(test_texel texel/texel_test.cpp)
nrg_add_test_suite(test_synth synth/synthetic_pattern_test.cpp)
nrg_add_test_suite(test_eval eval/synthetic_study_test.cpp eval/correspondence_score_test.cpp)
nrg_add_test_suite(test_edit edit/laplacian_editing_test.cpp edit/texel_replacement_test.cpp edit/texel_swap_test.cpp edit/edit_check_test.cpp edit/row_removal_test.cpp)
nrg_add_test_suite(test_correspond correspond/shape_correspondence_test.cpp correspond/map_extension_test.cpp)

nrg_add_test_suite(test_batch batch/batch_manifest_test.cpp batch/batch_run_test.cpp)
target_compile_definitions(test_batch PRIVATE NRG_CLI="$<TARGET_FILE:nrg_cli>"
                                              NRG_MPIRUN="$<$<BOOL:${NRG_WITH_MPI}>:${MPIEXEC_EXECUTABLE}>")
add_dependencies(test_batch nrg_cli)

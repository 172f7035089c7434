# The nrg library, as two static libraries: nrg_mesh (below) and nrg, which links it. CGAL stays
# inside mesh_io.cpp (and the test oracles).
# The mesh core (errors, atomic files, mesh, I/O, validation, topology, procedural shapes): all the
# fuzz targets need, so that the fuzz tree builds only this.
add_library(nrg_mesh STATIC
  nrg/core/atomic_file.cpp
  nrg/mesh/closest_point.cpp
  nrg/mesh/edge_graph_distance.cpp
  nrg/mesh/geometry.cpp
  nrg/mesh/mesh.cpp
  nrg/mesh/mesh_file_check.cpp
  nrg/mesh/mesh_io.cpp
  nrg/mesh/mesh_summary.cpp
  nrg/mesh/procedural_shapes.cpp
  nrg/mesh/taubin_smoothing.cpp
  nrg/mesh/topology.cpp
  nrg/mesh/validation.cpp
  nrg/mesh/vertex_list_file.cpp
)
add_library(nrg::mesh ALIAS nrg_mesh)
target_include_directories(nrg_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nrg_mesh PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL nanoflann::nanoflann)
target_compile_definitions(nrg_mesh PUBLIC NRG_VERSION="${PROJECT_VERSION}")
nrg_set_warnings(nrg_mesh)

add_library(nrg STATIC
  nrg/batch/batch_manifest.cpp
  nrg/batch/batch_mpi.cpp
  nrg/batch/batch_run.cpp
  nrg/core/thread_limit.cpp
  nrg/correspond/correspondence_output.cpp
  nrg/correspond/hyper_patch_collection.cpp
  nrg/correspond/map_extension.cpp
  nrg/correspond/patch_map.cpp
  nrg/correspond/shape_correspondence.cpp
  nrg/edit/disc_parameterization.cpp
  nrg/edit/edit_check.cpp
  nrg/edit/laplacian_editing.cpp
  nrg/edit/row_removal.cpp
  nrg/edit/texel_correspondence.cpp
  nrg/edit/texel_replacement.cpp
  nrg/edit/texel_swap.cpp
  nrg/eval/correspondence_benchmark.cpp
  nrg/eval/detection_score.cpp
  nrg/eval/plot_canvas.cpp
  nrg/eval/synthetic_study.cpp
  nrg/mesh/self_intersection.cpp
  nrg/geodesic/boundary_curve.cpp
  nrg/geodesic/exact_geodesic.cpp
  nrg/geodesic/geodesic_batch.cpp
  nrg/geodesic/pairwise_distance_cache.cpp
  nrg/geodesic/pairwise_geodesic.cpp
  nrg/geodesic/surface_point.cpp
  nrg/lp/integer_program.cpp
  nrg/lp/patch_selection_program.cpp
  nrg/lp/patch_selection_solver.cpp
  nrg/lp/block_selection.cpp
  nrg/patch/candidate_curves.cpp
  nrg/patch/candidate_patches.cpp
  nrg/patch/candidate_stage.cpp
  nrg/patch/curve_intersection.cpp
  nrg/patch/loop_regions.cpp
  nrg/patch/patch_collection.cpp
  nrg/patch/patch_score.cpp
  nrg/spectral/heat_kernel_diagonal.cpp
  nrg/spectral/heat_kernel_signature.cpp
  nrg/spectral/hks_samples.cpp
  nrg/spectral/laplace_eigenpairs.cpp
  nrg/spectral/laplacian.cpp
  nrg/spectral/sparse_inverse_diagonal.cpp
  nrg/structure/detect_structure.cpp
  nrg/structure/structure_output.cpp
  nrg/synth/synthetic_output.cpp
  nrg/synth/synthetic_pattern.cpp
  nrg/texel/geodesic_voronoi.cpp
  nrg/texel/similarity_icp.cpp
  nrg/texel/texel_extraction.cpp
  nrg/texel/texel_output.cpp
  nrg/texel/transform_sync.cpp
  nrg/view/structure_view.cpp
  ${NRG_VIEWER_PAGE_SOURCE}
)
add_library(nrg::nrg ALIAS nrg)
if(TARGET nrg_viewer_page)
  add_dependencies(nrg nrg_viewer_page)
endif()
target_include_directories(nrg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nrg
  PUBLIC nrg_mesh Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL TBB::tbb Spectra::Spectra PkgConfig::NRG_CBC PkgConfig::NRG_CLP nanoflann::nanoflann)
nrg_set_warnings(nrg)
if(NRG_PYTHON_ENABLED)
  # The static library also goes into the Python module, a shared object. Nothing interposes its
  # symbols, so calls between its own functions need not go through the PLT: without
  # -fno-semantic-interposition, PIC made the exact geodesics on the 20k torus grid 8% slower
  # (0.433 s against 0.398 s, measured with this flag and without PIC).
  set_target_properties(nrg nrg_mesh PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(nrg PRIVATE -fno-semantic-interposition)
    target_compile_options(nrg_mesh PRIVATE -fno-semantic-interposition)
  endif()
endif()
# CGAL's parameterization solves with Eigen.
set_source_files_properties(nrg/edit/disc_parameterization.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
if(NRG_WITH_MPI)
  # MPI stays inside batch_mpi.cpp.
  target_link_libraries(nrg PRIVATE MPI::MPI_CXX)
  set_source_files_properties(nrg/batch/batch_mpi.cpp PROPERTIES COMPILE_DEFINITIONS NRG_WITH_MPI)
endif()

add_executable(nrg_cli
  nrg/main.cpp
  nrg/cli_common.cpp
  nrg/cmd_batch.cpp
  nrg/cmd_geodesic.cpp
  nrg/cmd_info.cpp
  nrg/cmd_candidates.cpp
  nrg/cmd_correspond.cpp
  nrg/cmd_detect.cpp
  nrg/cmd_edit.cpp
  nrg/cmd_eval.cpp
  nrg/cmd_samples.cpp
  nrg/cmd_synth.cpp
  nrg/cmd_texels.cpp
  nrg/cmd_view.cpp
)
set_target_properties(nrg_cli PROPERTIES OUTPUT_NAME nrg RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(nrg_cli PRIVATE nrg::nrg CLI11::CLI11)
nrg_set_warnings(nrg_cli)

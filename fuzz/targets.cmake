# The fuzz targets (fuzz/fuzz_NAME.cc) and the formbench libraries each links; read by
# fuzz/CMakeLists.txt (libFuzzer binaries) and tests/fuzz/CMakeLists.txt (corpus replays in ctest).
set(FORMBENCH_FUZZ_TARGETS
  instance scene safetensors weights_metadata obs_layout gains
  run_record study tolerances summary trajectory simulate)
set(FORMBENCH_FUZZ_LIBS_instance formbench::lib)
set(FORMBENCH_FUZZ_LIBS_scene formbench::bench formbench::policy)
set(FORMBENCH_FUZZ_LIBS_safetensors formbench::policy)
set(FORMBENCH_FUZZ_LIBS_weights_metadata formbench::policy)
set(FORMBENCH_FUZZ_LIBS_obs_layout formbench::policy)
set(FORMBENCH_FUZZ_LIBS_gains formbench::policy)
set(FORMBENCH_FUZZ_LIBS_run_record formbench::bench)
set(FORMBENCH_FUZZ_LIBS_study formbench::bench)
set(FORMBENCH_FUZZ_LIBS_tolerances formbench::bench)
set(FORMBENCH_FUZZ_LIBS_summary formbench::bench)
set(FORMBENCH_FUZZ_LIBS_trajectory formbench::bench)
set(FORMBENCH_FUZZ_LIBS_simulate formbench::policy)

# Tests of formbench::baselines (one file per public header) and of `formbench formation`.
formbench_add_test(baselines_test
  raster_test.cc
  random_formation_test.cc
  dud_em_test.cc
  ccvt_test.cc
  formation_test.cc
  figure_test.cc
  LIBS formbench::baselines formbench::lib)
formbench_add_test(formation_cli_test formation_cli_test.cc LIBS formbench::lib)

# Tests of formbench::bench: the study runner, reports, compare, figures (library level) and
# the table3/table4/merge/compare/render command line (spawning the formbench binary).
formbench_add_test(bench_study_test study_test.cc LIBS formbench::bench)
formbench_add_test(bench_report_test report_test.cc LIBS formbench::bench)
formbench_add_test(bench_compare_test compare_test.cc LIBS formbench::bench)
formbench_add_test(bench_cli_test cli_test.cc LIBS formbench::bench formbench::policy)
formbench_add_test(bench_reliability_cli_test reliability_cli_test.cc LIBS formbench::bench)

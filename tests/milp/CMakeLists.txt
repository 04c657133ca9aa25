# Tests of formbench::milp. CBC (coinor-cbc) is run for real by formation_cbc_test; CGAL's exact
# LP solver is the independent oracle of brute_force_test (also of the esolver exact LP).
formbench_add_test(milp_dual_simplex_test dual_simplex_test.cc LIBS formbench::milp)
formbench_add_test(milp_formation_test formation_test.cc LIBS formbench::milp)
formbench_add_test(milp_formation_cbc_test formation_cbc_test.cc LIBS formbench::milp)
# search_parts_test checks the exact hull in rationals (gmpxx), brute_force_test the exact LP.
pkg_check_modules(GMPXX_TEST REQUIRED IMPORTED_TARGET gmpxx)
formbench_add_test(milp_brute_force_test brute_force_test.cc LIBS formbench::milp CGAL::CGAL
  PkgConfig::GMPXX_TEST)
formbench_add_test(milp_cli_test cli_test.cc LIBS formbench::milp)
formbench_add_test(milp_euclidean_polish_test euclidean_polish_test.cc LIBS formbench::milp)
formbench_add_test(milp_search_parts_test search_parts_test.cc LIBS formbench::milp
  PkgConfig::GMPXX_TEST)
formbench_add_test(milp_bench_milp_cli_test bench_milp_cli_test.cc LIBS formbench::milp)
# interval_test compares the outward-rounded intervals of the safe bounds with GMP rationals.
formbench_add_test(milp_interval_test interval_test.cc LIBS formbench::milp PkgConfig::GMPXX_TEST)
# parallel_test: the batched tree search is the same with any number of threads.
formbench_add_test(milp_parallel_test parallel_test.cc LIBS formbench::milp)

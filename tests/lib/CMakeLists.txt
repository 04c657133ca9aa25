formbench_add_test(lib_geometry_test geometry_test.cc LIBS formbench::lib)
formbench_add_test(lib_load_model_test load_model_test.cc LIBS formbench::lib)
formbench_add_test(lib_generators_test generators_test.cc LIBS formbench::lib)
formbench_add_test(lib_cli_test cli_test.cc LIBS formbench::lib)

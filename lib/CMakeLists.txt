# formbench::lib — geometry, mass and load model, scenes, instance I/O, SVG.
# Depends on: Eigen (load model's complete orthogonal decomposition), CGAL + GMP/MPFR (exact
# validation, rectangle unions, convex decomposition; only in src/cgal_polygon.cc),
# nlohmann-json (instance and scene files).
add_library(formbench_lib
  src/geometry.cc
  src/cgal_polygon.cc
  src/load_model.cc
  src/mass_model.cc
  src/generators.cc
  src/scene.cc
  src/instance.cc
  src/io.cc
  src/svg.cc
)
add_library(formbench::lib ALIAS formbench_lib)
target_include_directories(formbench_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(formbench_lib PUBLIC cxx_std_17)
target_link_libraries(formbench_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL formbench_warnings)
# CGAL's arrangement iterators (used by its Boolean set operations) static_cast DCEL base objects
# to the arrangement's derived face/halfedge types, which UBSan's vptr check reports on every
# rectangle union (CGAL issue #9140, open, fix proposed in PR #9141; reported before as #5241,
# closed, and for do_intersect as #9525, open; checked 2026-12-15). The sanitizer and fuzz
# builds turn that single check off for the single translation unit that includes CGAL; every
# other check stays on there, and vptr stays on everywhere else.
if(FORMBENCH_SANITIZE OR FORMBENCH_FUZZ)
  set_source_files_properties(src/cgal_polygon.cc PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# pgdvio_drift: graph-based drift suppression (Sec. III-F): drift detection (Algorithm 1:
# plane-patch relations and graphs, affinities, linear assignment, graph matching (FGM, spectral),
# the checks) and the de-drift update.
find_package(Boost 1.74 REQUIRED)  # headers only: Boost.Geometry
add_library(pgdvio_drift
  polygon_2d.cpp
  patch_geometry.cpp
  patch_relations.cpp
  patch_graph.cpp
  match_problem.cpp
  affinity.cpp
  linear_assignment.cpp
  fgm_matcher.cpp
  spectral_matcher.cpp
  ground_overlap.cpp
  constraint_check.cpp
  unary_check.cpp
  curved_surface_check.cpp
  drift_detector.cpp
  de_drift_update.cpp
)
target_include_directories(pgdvio_drift PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pgdvio_drift
  PUBLIC pgdvio::core pgdvio::state Eigen3::Eigen
  PRIVATE Boost::headers pgdvio::warnings)
add_library(pgdvio::drift ALIAS pgdvio_drift)
# GCC 12 reports -Wmaybe-uninitialized inside Boost.Geometry's own templates (rescale_policy,
# point_in_geometry) once they are inlined here; the warning is about Boost's code, not ours.
set_source_files_properties(polygon_2d.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

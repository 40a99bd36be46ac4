pgdvio_add_test(test_drift
  SOURCES test_linear_assignment.cpp test_patch_relations.cpp test_match_problem.cpp
          test_graph_matching.cpp test_drift_detector.cpp
  LIBS pgdvio::drift)

# Not a test: the revisit diagnosis of drift detection against a simulation's ground truth
# (tests/drift/drift_revisit_diagnosis.cpp says how to run it).
add_executable(drift_revisit_diagnosis drift_revisit_diagnosis.cpp)
target_link_libraries(drift_revisit_diagnosis PRIVATE pgdvio::estimator pgdvio::eval pgdvio::io fmt::fmt pgdvio::warnings)

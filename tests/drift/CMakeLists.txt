pgdvio_add_test(test_drift
  SOURCES test_linear_assignment.cpp test_patch_relations.cpp test_match_problem.cpp
          test_graph_matching.cpp test_drift_detector.cpp
  LIBS pgdvio::drift)

# Not a test: the revisit diagnosis of drift detection against a simulation's ground truth
# (tests/drift/drift_revisit_diagnosis.cpp says how to run it).
add_executable(drift_revisit_diagnosis drift_revisit_diagnosis.cpp)
target_link_libraries(drift_revisit_diagnosis PRIVATE pgdvio::estimator pgdvio::eval pgdvio::io fmt::fmt pgdvio::warnings)

# Not a test: how the large true planes become landmarks over a run (tests/drift/plane_history.cpp).
add_executable(plane_history plane_history.cpp)
target_link_libraries(plane_history PRIVATE pgdvio::estimator pgdvio::eval pgdvio::io fmt::fmt pgdvio::warnings)

# height_oracle.py against a loop whose estimate has a known height and horizontal error.
# (The top CMakeLists.txt sets Python3_EXECUTABLE to Debian's python3.)
if(Python3_EXECUTABLE)
  add_test(NAME drift.height_oracle COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_height_oracle.py)
  # start_frame_errors.py against an estimate with known position and yaw error rates.
  add_test(NAME drift.start_frame_errors COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_start_frame_errors.py)
endif()

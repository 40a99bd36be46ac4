pgdvio_add_test(test_api SOURCES test_odometry.cpp test_recording.cpp
                LIBS pgdvio::api pgdvio::sim pgdvio::eval nlohmann_json::nlohmann_json)

# The installed package and the .deb check what users get, a Release library; an instrumented
# one is not shipped (and programs built against it without the sanitizers cannot start before
# the ASan runtime), so the sanitizer build leaves these two out.
if(NOT PGDVIO_SANITIZE)
# The installed package: install to a temporary prefix, build examples/ against it with
# find_package(pgdvio), run the example on a short simulated sequence (installed_example.cmake).
add_test(NAME api.installed_example
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_example
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_example.cmake)
set_tests_properties(api.installed_example PROPERTIES TIMEOUT 600 LABELS install)

# The .deb: built with CPack and checked by scripts/package (contents, dependencies on an empty
# Debian 12, dpkg into an empty root, the example against the installed package).
add_test(NAME api.deb_package COMMAND ${PROJECT_SOURCE_DIR}/scripts/package)
set_tests_properties(api.deb_package PROPERTIES TIMEOUT 900 LABELS install
  ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR};NO_BUILD=1;OUT_DIR=${CMAKE_CURRENT_BINARY_DIR}")
endif()

# The Python module's tests (pytest from Debian), run with the module from this build.
if(TARGET pgdvio_python)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:pgdvio_python>;PGDVIO_CLI=$<TARGET_FILE:pgdvio>;PGDVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

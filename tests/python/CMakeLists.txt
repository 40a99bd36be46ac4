# The Python module's tests (pytest from Debian), run with the module from this build.
if(TARGET pgdvio_python)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:pgdvio_python>;PGDVIO_CLI=$<TARGET_FILE:pgdvio>;PGDVIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(PGDVIO_SANITIZE)
    # python3 is not instrumented: preload the sanitizer runtime (cmake/Sanitizers.cmake). CPython leaves its own objects to the
    # end of the process by design, so leak checking is off for this test (the module's code is
    # leak-checked through the C++ tests of the same library).
    set_property(TEST python.pytest APPEND PROPERTY ENVIRONMENT
                 "LD_PRELOAD=${PGDVIO_SANITIZER_PRELOAD};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()

# Instrumented builds, each in its own build folder:
#   PGDVIO_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer for the whole project
#                       (scripts/test --sanitize, build-sanitize/); any UB report aborts the test.
#   PGDVIO_FUZZ=ON      the libFuzzer targets in fuzz/ (clang only; implies the sanitizers and
#                       instruments every project library for coverage). docs/robustness.md.
option(PGDVIO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PGDVIO_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies PGDVIO_SANITIZE)" OFF)

if(PGDVIO_SANITIZE OR PGDVIO_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # A program not built with the sanitizers (python3) can load an instrumented library only with
  # the ASan runtime preloaded: it must come first in the process's library list. libstdc++ is
  # preloaded with it, or the first C++ exception the module throws aborts the process.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE cxx_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(PGDVIO_SANITIZER_PRELOAD "${asan_runtime}:${cxx_runtime}")
endif()
if(PGDVIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PGDVIO_FUZZ needs clang (libFuzzer): CXX=clang++-14 cmake -DPGDVIO_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

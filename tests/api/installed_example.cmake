# ctest api.installed_example: cmake --install into a fresh prefix, build examples/ against it
# (find_package(pgdvio) through CMAKE_PREFIX_PATH only), run it on 5 s of the installed office
# scene, simulated in memory, with an ATE bound. -DBUILD_DIR -DSOURCE_DIR -DWORK_DIR.
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " cmd)
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/pgdvio/odometry.hpp include/pgdvio/version.hpp share/pgdvio/scenes/office.yaml)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_PREFIX_PATH=${prefix})
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
# Measured 0.0159 m (planes, 5 s at 320x240, 133 poses); the bound catches a filter that stops
# tracking, not small changes to it.
step(${WORK_DIR}/build/pgdvio_example ${prefix}/share/pgdvio/scenes/office.yaml 5 --max-ate 0.05)
file(REMOVE_RECURSE ${WORK_DIR})

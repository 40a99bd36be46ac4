# pgdvio as an installed library (docs/api.md): libpgdvio.so with every project library inside,
# the headers, a CMake package (find_package(pgdvio) -> pgdvio::pgdvio), the command line, the
# Python module, and a .deb through CPack. Included by the top CMakeLists.txt after src/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Every static library defined in `dir`, subdirectories included (a library added to src/
# later is picked up without a list to keep in step).
function(pgdvio_collect_static_libraries dir out)
  set(found "")
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    pgdvio_collect_static_libraries(${sub} sub_found)
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
set(PGDVIO_STATIC_LIBRARIES "")
get_property(pgdvio_top_dirs DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
foreach(dir IN LISTS pgdvio_top_dirs)
  if(dir MATCHES "^${PROJECT_SOURCE_DIR}/src/")
    pgdvio_collect_static_libraries(${dir} libs)
    list(APPEND PGDVIO_STATIC_LIBRARIES ${libs})
  endif()
endforeach()

# The libraries go into a shared object (and the Python module), so they are compiled as
# position-independent code. -fno-semantic-interposition keeps GCC inlining and calling them
# directly as it does without -fPIC (no one interposes pgdvio's own functions).
set_target_properties(${PGDVIO_STATIC_LIBRARIES} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib IN LISTS PGDVIO_STATIC_LIBRARIES)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/include/pgdvio/version.hpp @ONLY)

# libpgdvio.so: every static library whole (so every installed header has its code), their own
# dependencies (OpenCV modules, ROS bag libraries, PLplot, ...) linked privately. Its public
# interface is the headers plus Eigen, OpenCV core, yaml-cpp and nlohmann-json, which they include.
add_library(pgdvio_shared SHARED ${PROJECT_SOURCE_DIR}/src/api/library_version.cpp)
set_target_properties(pgdvio_shared PROPERTIES
  OUTPUT_NAME pgdvio EXPORT_NAME pgdvio
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set(pgdvio_whole "")
foreach(lib IN LISTS PGDVIO_STATIC_LIBRARIES)
  string(APPEND pgdvio_whole " $<TARGET_FILE:${lib}>")
endforeach()
target_link_options(pgdvio_shared PRIVATE "SHELL:-Wl,--whole-archive${pgdvio_whole} -Wl,--no-whole-archive"
                    "LINKER:--no-undefined")
target_link_libraries(pgdvio_shared
  PUBLIC Eigen3::Eigen opencv_core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE ${PGDVIO_STATIC_LIBRARIES} pgdvio::warnings)
target_include_directories(pgdvio_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pgdvio_shared PUBLIC cxx_std_20)

set(PGDVIO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pgdvio)
install(TARGETS pgdvio_shared EXPORT pgdvioTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Every library's public headers (src/<stage>/include, src/io/rosbag/include: no ROS types).
file(GLOB pgdvio_include_dirs LIST_DIRECTORIES true
     ${PROJECT_SOURCE_DIR}/src/*/include ${PROJECT_SOURCE_DIR}/src/*/*/include)
foreach(dir IN LISTS pgdvio_include_dirs)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/include/pgdvio/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pgdvio)
install(EXPORT pgdvioTargets NAMESPACE pgdvio:: DESTINATION ${PGDVIO_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pgdvioConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pgdvioConfig.cmake INSTALL_DESTINATION ${PGDVIO_CMAKE_DIR})
# 0.x: a new minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pgdvioConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pgdvioConfig.cmake ${PROJECT_BINARY_DIR}/pgdvioConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/pgdvioOpenCVCore.cmake
        DESTINATION ${PGDVIO_CMAKE_DIR})

# The command line and the presets and scenes its documentation uses.
install(TARGETS pgdvio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config ${PROJECT_SOURCE_DIR}/scenes
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pgdvio)

# `install` and cpack install what is built without building the whole tree (tests, benchmarks)
# first: scripts/package builds the installed targets, then packages them.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

# The .deb (cpack -G DEB in the build folder; scripts/package builds and checks it). Runtime
# dependencies come from dpkg-shlibdeps; the -dev packages are those the installed headers and
# CMake package need.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pgdvio)
set(CPACK_PACKAGE_VENDOR "pgdvio")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "RGB-D + IMU odometry with plane landmarks (PGD-VIO): library, command line, Python module")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "pgdvio developers <pgdvio@users.noreply.github.com>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), libopencv-core-dev, libyaml-cpp-dev, nlohmann-json3-dev, python3-numpy")
include(CPack)

# The target opencv_core for the installed pgdvio package. Debian's per-module package
# libopencv-core-dev ships no OpenCVConfig.cmake (only the umbrella libopencv-dev does), so
# when find_package(OpenCV) finds nothing the target is made from the header and the library.
if(NOT TARGET opencv_core)
  find_package(OpenCV QUIET COMPONENTS core)
endif()
if(NOT TARGET opencv_core)
  find_path(PGDVIO_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  find_library(PGDVIO_OPENCV_core_LIBRARY opencv_core)
  if(PGDVIO_OPENCV_INCLUDE_DIR AND PGDVIO_OPENCV_core_LIBRARY)
    add_library(opencv_core SHARED IMPORTED)
    set_target_properties(opencv_core PROPERTIES
      IMPORTED_LOCATION ${PGDVIO_OPENCV_core_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${PGDVIO_OPENCV_INCLUDE_DIR})
  endif()
endif()

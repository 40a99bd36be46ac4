# Debian splits OpenCV into per-module -dev packages, and only the umbrella libopencv-dev (which
# drags in GUI and video-I/O stacks) ships OpenCVConfig.cmake. pgdvio needs six modules, so it
# makes imported targets opencv_<module> from the per-module packages' headers and libraries.
find_path(PGDVIO_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs video features2d calib3d flann)
  if(NOT TARGET opencv_${module})
    find_library(PGDVIO_OPENCV_${module}_LIBRARY opencv_${module})
    if(PGDVIO_OPENCV_${module}_LIBRARY)
      add_library(opencv_${module} SHARED IMPORTED)
      set_target_properties(opencv_${module} PROPERTIES
        IMPORTED_LOCATION ${PGDVIO_OPENCV_${module}_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${PGDVIO_OPENCV_INCLUDE_DIR})
    endif()
  endif()
endforeach()
foreach(module core imgproc imgcodecs video features2d calib3d)
  if(NOT TARGET opencv_${module})
    message(FATAL_ERROR "OpenCV module ${module} not found: install libopencv-${module}-dev")
  endif()
endforeach()

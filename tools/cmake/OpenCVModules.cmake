# Debian ships OpenCV's CMake package only with the libopencv-dev metapackage,
# which pulls in every module (VTK, contrib, dnn ...). We install just the
# modules we use (libopencv-<module>-dev) and import them here.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module IN ITEMS core imgproc imgcodecs calib3d videoio)
  find_library(OPENCV_${module}_LIBRARY opencv_${module})
  if(OPENCV_${module}_LIBRARY AND NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} SHARED IMPORTED)
    set_target_properties(OpenCV::${module} PROPERTIES
      IMPORTED_LOCATION ${OPENCV_${module}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
  endif()
endforeach()
foreach(module IN ITEMS core imgproc imgcodecs calib3d videoio)
  if(NOT TARGET OpenCV::${module})
    message(FATAL_ERROR "OpenCV module ${module} not found: run tools/setup/install-deps.sh")
  endif()
endforeach()

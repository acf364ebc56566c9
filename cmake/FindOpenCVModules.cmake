# FindOpenCVModules: Debian's per-module OpenCV -dev packages (core, imgproc, imgcodecs) ship
# no OpenCVConfig.cmake (only the 1.4 GB libopencv-dev metapackage does), so find them by hand.
# Provides OpenCV::core, OpenCV::imgproc, OpenCV::imgcodecs.
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_ocv_vars OpenCVModules_INCLUDE_DIR)
foreach(_m core imgproc imgcodecs)
  find_library(OpenCVModules_${_m}_LIBRARY opencv_${_m})
  list(APPEND _ocv_vars OpenCVModules_${_m}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules REQUIRED_VARS ${_ocv_vars})
if(OpenCVModules_FOUND)
  foreach(_m core imgproc imgcodecs)
    if(NOT TARGET OpenCV::${_m})
      add_library(OpenCV::${_m} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${_m} PROPERTIES
        IMPORTED_LOCATION "${OpenCVModules_${_m}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}")
    endif()
  endforeach()
  set_property(TARGET OpenCV::imgproc APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::core)
  set_property(TARGET OpenCV::imgcodecs APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgproc)
endif()
mark_as_advanced(${_ocv_vars})

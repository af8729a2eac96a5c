# twin_imaging: CT slice stacks, core masks, segmentation, void profiles, grain labels, phantoms.
# OpenCV, VTK and Eigen are private.
# Debian's per-module OpenCV packages (libopencv-{core,imgproc,imgcodecs,photo}-dev) ship headers and
# libraries but no CMake config (that comes with libopencv-dev, which pulls in every module and a GUI
# stack), so the four modules are found directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(OPENCV_MODULE_LIBS)
foreach(module core imgproc imgcodecs photo)
  find_library(OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  list(APPEND OPENCV_MODULE_LIBS ${OPENCV_${module}_LIBRARY})
endforeach()
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(GDCM REQUIRED)  # Debian's libgdcm-dev: DICOM series
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
add_library(twin_imaging
  dicom_series.cpp
  drift.cpp
  envelope.cpp
  grains.cpp
  labels_vti.cpp
  phantom.cpp
  phantom_packing.cpp
  slice_stack.cpp
  thresholds.cpp
  uncertainty.cpp
  void_profile.cpp
)
pavetwin_target(twin_imaging)
target_link_libraries(twin_imaging PUBLIC twin_common PRIVATE ${OPENCV_MODULE_LIBS} OpenMP::OpenMP_CXX gdcmMSFF fmt::fmt Eigen3::Eigen ${VTK_LIBRARIES})
target_include_directories(twin_imaging SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})

# twin_compare: void profiles of packings (exact and by virtual scan), lab-versus-simulation metrics,
# the HTML report (with its roller section) and which recorded trade-off curve it reads. VTK (base64) is private.
find_package(VTK REQUIRED COMPONENTS CommonCore IOCore)
add_library(twin_compare
  html_report.cpp
  ladder_fit.cpp
  packing_profile.cpp
  profile_metrics.cpp
  recorded_curve.cpp
  roller_report.cpp
)
pavetwin_target(twin_compare)
target_link_libraries(twin_compare PUBLIC twin_common twin_imaging PRIVATE fmt::fmt ${VTK_LIBRARIES})

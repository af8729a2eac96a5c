# twin_common: what every module shares: units, the YAML reader, CSV tables, the paper's tables,
# atomic files, progress and cancellation. Depends on nothing else of ours.
add_library(twin_common
  atomic_file.cpp
  cancel.cpp
  config.cpp
  csv_table.cpp
  paper_tables.cpp
  progress.cpp
  units.cpp
)
pavetwin_target(twin_common)
target_link_libraries(twin_common PUBLIC fmt::fmt PRIVATE yaml-cpp)
target_compile_definitions(twin_common PRIVATE PAVETWIN_DATA_DIR="${PAVETWIN_DATA_DIR}")

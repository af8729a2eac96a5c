# pavetwin_target(<target>): the project's compile settings for one of its own targets:
# C++20, warnings on (-Wall -Wextra -Wpedantic), and the source root as include root so
# headers are included as "module/file.h"; -march=native with PAVETWIN_NATIVE.
# -fno-math-errno: the maths functions need not set errno (nothing here reads it after them), so a
# square root is one instruction instead of one with a branch to the library's call for negative
# arguments; results are the same bit for bit (bench/results/instructions.md).
function(pavetwin_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
  if(PAVETWIN_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
endfunction()

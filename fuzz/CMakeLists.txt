# libFuzzer targets (LAPDEFORM_BUILD_FUZZ=ON; clang only: CC=clang-14 CXX=clang++-14). The
# library is instrumented for coverage and built with AddressSanitizer and UBSan, like the
# targets, so that a fault inside it stops the run at once.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LAPDEFORM_BUILD_FUZZ needs clang's libFuzzer (e.g. CXX=clang++-14)")
endif()

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(lapdeform PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})

# The option table, instrumented too.
target_compile_options(lapdeform_options PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})

set(fuzz_targets obj_reader off_ply_reader stl_reader selection ids deform writers options graph)
foreach(name ${fuzz_targets})
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_libraries(fuzz_${name} PRIVATE lapdeform::lapdeform lapdeform_warnings)
endforeach()
target_link_libraries(fuzz_options PRIVATE lapdeform::options)

# The viewer's script parser and model (lapdeform::view, instrumented too; its model draws
# through lapdeform::render, so it needs that library; the window is not linked).
if(TARGET lapdeform_view)
  target_compile_options(lapdeform_view PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  add_executable(fuzz_view_script view_script_fuzzer.cpp)
  target_compile_options(fuzz_view_script PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_options(fuzz_view_script PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_libraries(fuzz_view_script PRIVATE lapdeform::view lapdeform_warnings)
endif()

# libFuzzer targets (LAPDEFORM_BUILD_FUZZ=ON; clang only: CC=clang-14 CXX=clang++-14). The
# library is instrumented for coverage and built with AddressSanitizer and UBSan, like the
# targets, so that a fault inside it stops the run at once.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LAPDEFORM_BUILD_FUZZ needs clang's libFuzzer (e.g. CXX=clang++-14)")
endif()

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(lapdeform PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})

foreach(name obj_reader off_ply_reader stl_reader selection ids deform)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_libraries(fuzz_${name} PRIVATE lapdeform::lapdeform lapdeform_warnings)
endforeach()

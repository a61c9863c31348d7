# CGDA_FUZZ=ON: every target of the build instrumented for libFuzzer's
# coverage and checked by AddressSanitizer and UndefinedBehaviorSanitizer.
# libFuzzer comes with clang (Debian: clang-14, libclang-rt-14-dev), so this
# build is clang's only; the default build is not touched.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CGDA_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                      "found ${CMAKE_CXX_COMPILER_ID} (scripts/fuzz.sh does it)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g1)
add_link_options(-fsanitize=address,undefined)

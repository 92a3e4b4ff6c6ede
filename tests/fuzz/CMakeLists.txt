# libFuzzer target for the SDL parser: configure with -DRIS_FUZZ=ON and clang, e.g.
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DRIS_FUZZ=ON -DRIS_TESTS=OFF -DRIS_BENCH=OFF
#   cmake --build build-fuzz --target fuzz_parser
#   build-fuzz/bin/fuzz_parser -max_len=4096 -timeout=5 work-corpus tests/fuzz/corpus
# In a fuzz build ris_common itself is instrumented for coverage and built with ASan and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RIS_FUZZ needs clang (libFuzzer): CXX=clang++")
endif()
set(RIS_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -g)
target_compile_options(ris_common PRIVATE -fsanitize=fuzzer-no-link ${RIS_FUZZ_FLAGS})
add_executable(fuzz_parser fuzz_parser.cpp)
target_compile_options(fuzz_parser PRIVATE -fsanitize=fuzzer ${RIS_FUZZ_FLAGS})
target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_parser PRIVATE ris_common)

# libFuzzer target for the SDL parser: configure with -DRIS_FUZZ=ON and clang, e.g.
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DRIS_FUZZ=ON -DRIS_TESTS=OFF -DRIS_BENCH=OFF
#   cmake --build build-fuzz --target fuzz_parser
#   build-fuzz/bin/fuzz_parser -max_len=4096 -timeout=5 work-corpus tests/fuzz/corpus
# The scene sources are compiled again here with coverage instrumentation and ASan/UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RIS_FUZZ needs clang (libFuzzer): CXX=clang++")
endif()
file(GLOB RIS_FUZZ_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/common/scene/*.cpp)
add_executable(fuzz_parser fuzz_parser.cpp ${RIS_FUZZ_SCENE_SOURCES})
target_compile_options(fuzz_parser PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_parser PRIVATE glm::glm)
target_compile_definitions(fuzz_parser PRIVATE GLM_ENABLE_EXPERIMENTAL)

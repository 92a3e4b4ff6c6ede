# ris — Realistic Image Synthesis, step by step.
# Layout and conventions: see README.md and DESIGN (shared/DESIGN.md).
cmake_minimum_required(VERSION 3.20)
project(ris LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RIS_WERROR "Treat warnings as errors (on in CI)" OFF)
option(RIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RIS_TESTS "Build the tests" ON)
option(RIS_BENCH "Build the benchmarks" ON)
option(RIS_SIMD "The SSE and AVX kernels (OFF: their scalar references everywhere; ./ris test-scalar)" ON)
option(RIS_NATIVE "Compile for the building machine's processor (-march=native -ffp-contract=off)" ON)
option(RIS_LTO "Link the chapter programs with link-time optimisation (GCC Release builds)" ON)

add_compile_options(-Wall -Wextra)
if(RIS_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # -O3, not -O2: at -O2 GCC leaves small helpers of every path vertex (Triangle::normal,
  # Bsdf::lobe_pmf) as calls. Both keep IEEE semantics (no -ffast-math: the stability suite
  # depends on them), so the images are the same bytes.
  # -Wno-restrict: at -O3 GCC 12 warns falsely that std::string's operator+ copies overlapping
  # memory (GCC bug 105329), which -Werror would turn into a failed build.
  add_compile_options(-O3 -Wno-restrict)
endif()
if(NOT RIS_SIMD)
  add_compile_definitions(RIS_NO_SIMD=1)
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-march=native -ffp-contract=off" RIS_HAVE_MARCH_NATIVE)
if(RIS_NATIVE AND NOT RIS_HAVE_MARCH_NATIVE)
  message(STATUS "RIS_NATIVE: the compiler takes no -march=native; building for its default processor")
endif()
if(RIS_NATIVE AND RIS_HAVE_MARCH_NATIVE)
  # On by default: the course is built where it runs. Every instruction the building processor
  # has (AVX2, FMA, AVX-512 where present) for the compiler's own code, as SmallVCM is built; the
  # binary then runs only on processors like it (-DRIS_NATIVE=OFF for a portable one).
  # -ffp-contract=off: no a * b + c is contracted into one fused multiply-add, the one way -march
  # could change a float result without -ffast-math, so the images stay the same bytes as the
  # portable build's (the hand-written kernels choose SSE or AVX at run time either way).
  add_compile_options(-march=native -ffp-contract=off)
endif()
# Link-time optimisation for the chapter programs only: the core's objects carry both their
# ordinary code and GCC's intermediate form (-ffat-lto-objects), so a chapter's link may inline
# across the core's files while the tests, tools and benchmarks link the ordinary code without
# optimising the core again. The same operations in the same order (-ffp-contract=off, no
# -ffast-math): the images are the same bytes.
set(RIS_LTO_ON OFF)
if(RIS_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT RIS_SANITIZE
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(RIS_LTO_ON ON)
  if(CMAKE_CXX_COMPILER_AR)
    set(CMAKE_AR ${CMAKE_CXX_COMPILER_AR})
  endif()
  if(CMAKE_CXX_COMPILER_RANLIB)
    set(CMAKE_RANLIB ${CMAKE_CXX_COMPILER_RANLIB})
  endif()
endif()
if(RIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex, std::function)
  # when the sanitizers instrument it; they stay warnings there.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(tinyexr REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

# Every target includes headers from the repository root: #include "common/math.hpp".
include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(chapters)
if(RIS_LTO_ON)
  # GCC's linker plugin optimises at link time whatever objects carry the intermediate form,
  # -flto or not: the programs below link the core's ordinary code (-fno-lto).
  add_link_options(-fno-lto)
endif()
add_subdirectory(tools)
if(RIS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIS_BENCH)
  add_subdirectory(bench)
endif()
if(RIS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

cmake_minimum_required(VERSION 3.25)
project(nrg VERSION 0.1.0 DESCRIPTION "Near-regular structure discovery on triangle meshes" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NRG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NRG_BUILD_BENCH "Build the benchmarks" ON)
option(NRG_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(NRG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NRG_WERROR "Treat warnings as errors" ON)
option(NRG_BUILD_VIEWER "Compile in the HTML viewer page (needs Node.js, npm and the npm registry)" ON)
set(NRG_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
set(NRG_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the real test meshes (tests skip when it is absent)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(NrgDependencies)
include(NrgWarnings)
include(NrgViewer)
include(NrgPython)

if(NRG_SANITIZE)
  # UBSan without its null and alignment checks: they instrument every pointer and reference use in
  # Eigen's expression templates, and took a quarter to a third of the sanitizer tree's compile time
  # (row_removal.cpp: 48 s with them, 31 s without; cmd_eval.cpp: 30 s and 22 s). A null dereference
  # still stops the run: ASan reports it as a SEGV with its stack.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NRG_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NRG_BUILD_FUZZ needs clang++ (Debian packages clang and libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
if(NOT NRG_BUILD_FUZZ)
  add_subdirectory(apps)
endif()

if(NRG_BUILD_TESTS OR NRG_BUILD_FUZZ)
  enable_testing()
endif()
if(NRG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(NRG_PYTHON_ENABLED)
  add_subdirectory(python)
endif()
if(NRG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(NRG_BUILD_BENCH AND NRG_BUILD_TESTS AND NOT NRG_SANITIZE AND NOT NRG_BUILD_FUZZ)
  add_subdirectory(bench)
endif()

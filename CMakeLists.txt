cmake_minimum_required(VERSION 3.22)
project(mimic VERSION 0.1.0 LANGUAGES CXX)

# mimic: human motion capture -> humanoid robot trajectories. See README.md and docs/ARCHITECTURE.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MIMIC_WERROR "Treat warnings as errors" OFF)
option(MIMIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIMIC_FUZZ "Build the fuzz targets with libFuzzer (needs clang)" OFF)
option(MIMIC_BENCH "Build the Google Benchmark programs" ON)
option(MIMIC_TESTS "Build the tests" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(mimic_warnings INTERFACE)
target_compile_options(mimic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                -Wold-style-cast -Wcast-align)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports std::string concatenation at -O3 as overlapping memcpy (GCC bug 105651).
  target_compile_options(mimic_warnings INTERFACE -Wno-restrict)
endif()
if(MIMIC_WERROR)
  target_compile_options(mimic_warnings INTERFACE -Werror)
endif()

if(MIMIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIMIC_FUZZ)
  # Instrument everything for coverage; the fuzz executables add the libFuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# formats/: readers and writers -> MarkerTake, SkeletonTake, robot motions.
file(GLOB MIMIC_FORMATS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/formats/*.cpp)
add_library(mimic_formats STATIC ${MIMIC_FORMATS_SOURCES})
target_include_directories(mimic_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_formats PUBLIC Eigen3::Eigen PRIVATE assimp::assimp mimic_warnings)

# src/: the library, one folder per pipeline stage.
file(GLOB_RECURSE MIMIC_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(mimic_core STATIC ${MIMIC_CORE_SOURCES})
target_include_directories(mimic_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_core PUBLIC mimic_formats Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE PkgConfig::URDFDOM mimic_warnings)
target_compile_definitions(mimic_core PUBLIC MIMIC_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

# cli/: the `mimic` command, one file per subcommand.
file(GLOB MIMIC_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
add_executable(mimic ${MIMIC_CLI_SOURCES})
target_link_libraries(mimic PRIVATE mimic_core CLI11::CLI11 nlohmann_json::nlohmann_json mimic_warnings)
target_compile_definitions(mimic PRIVATE MIMIC_VERSION="${PROJECT_VERSION}")

if(MIMIC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

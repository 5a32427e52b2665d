# Tests: one GoogleTest executable per tests/*_test.cpp, benchmarks in tests/bench, fuzz targets in
# tests/fuzz. Real data is read from ../shared/data (MIMIC_DATA_DIR overrides); tests that need it
# skip with a message when it is absent.
find_package(GTest REQUIRED)
include(GoogleTest)

set(MIMIC_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data (mocap/, robots/)")

add_library(mimic_test_support STATIC test_support.cpp)
target_link_libraries(mimic_test_support PUBLIC mimic_library GTest::gtest mimic_warnings)
# PRIVATE: only test_support.cpp knows the paths, so test objects do not depend on the clone's path.
target_compile_definitions(mimic_test_support PRIVATE
  MIMIC_DATA_DIR="${MIMIC_DATA_DIR}"
  MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MIMIC_CLI_PATH="$<TARGET_FILE:mimic>")
add_dependencies(mimic_test_support mimic)

# Optional cross-check libraries (KDL, DART) used by some tests and benchmarks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(KDL IMPORTED_TARGET orocos-kdl)
pkg_check_modules(KDL_PARSER IMPORTED_TARGET kdl_parser)
# Debian's kdl_parser.pc requires ROS's urdf.pc -> pluginlib.pc, which Debian does not ship, so the
# module check fails: fall back to the library and header themselves.
if(NOT KDL_PARSER_FOUND)
  find_library(KDL_PARSER_LIBRARY kdl_parser)
  find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
  if(KDL_PARSER_LIBRARY AND KDL_PARSER_INCLUDE_DIR)
    add_library(PkgConfig::KDL_PARSER INTERFACE IMPORTED)
    set_target_properties(PkgConfig::KDL_PARSER PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${KDL_PARSER_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${KDL_PARSER_LIBRARY};PkgConfig::URDFDOM")
    set(KDL_PARSER_FOUND TRUE)
  endif()
endif()

# DART (libdart-dev, libdart-utils-urdf-dev): the self-collision cross-check's reference.
find_package(DART 6 QUIET CONFIG COMPONENTS utils-urdf)

file(GLOB MIMIC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${MIMIC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mimic_test_support GTest::gtest_main GTest::gmock)
  if(name MATCHES "kdl" AND KDL_FOUND AND KDL_PARSER_FOUND)
    target_link_libraries(${name} PRIVATE PkgConfig::KDL PkgConfig::KDL_PARSER)
  endif()
  if(name MATCHES "dart" AND DART_FOUND)
    target_link_libraries(${name} PRIVATE dart dart-utils-urdf)
    target_compile_definitions(${name} PRIVATE MIMIC_HAVE_DART=1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Fuzz targets: each tests/fuzz/fuzz_*.cpp defines LLVMFuzzerTestOneInput. With MIMIC_FUZZ (clang)
# they link libFuzzer; otherwise they link replay_main.cpp and ctest replays the committed corpus
# (tests/fuzz/corpus/<target>/) so every crash once found stays fixed.
file(GLOB MIMIC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(src ${MIMIC_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(MIMIC_FUZZ)
    add_executable(${name} ${src})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${src} fuzz/replay_main.cpp)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
      add_test(NAME ${name}_corpus_replay COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
    endif()
  endif()
  target_link_libraries(${name} PRIVATE mimic_library mimic_warnings)
endforeach()

if(MIMIC_BENCH)
  find_package(benchmark REQUIRED)
  # Benchmarks named *dart* compare with DART (libdart-dev); optional, only they link it.
  find_package(DART 6.12 QUIET CONFIG COMPONENTS utils-urdf)
  file(GLOB MIMIC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(src ${MIMIC_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    if(name MATCHES "dart" AND NOT DART_FOUND)
      message(STATUS "DART not found: ${name} is not built")
      continue()
    endif()
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE mimic_test_support benchmark::benchmark)
    if(name MATCHES "dart")
      target_link_libraries(${name} PRIVATE dart dart-utils-urdf)
    endif()
    if(name MATCHES "kdl|robot|ik" AND KDL_FOUND AND KDL_PARSER_FOUND)
      target_link_libraries(${name} PRIVATE PkgConfig::KDL PkgConfig::KDL_PARSER)
    endif()
    if(name MATCHES "dart|self_collision" AND DART_FOUND)
      target_link_libraries(${name} PRIVATE dart dart-utils-urdf)
      target_compile_definitions(${name} PRIVATE MIMIC_HAVE_DART=1)
    endif()
  endforeach()
endif()

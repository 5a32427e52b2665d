# src/: the library, one static library per pipeline stage, declared in pipeline order. A stage
# links the stages before it that it uses, and may include only their headers and its own: the
# build checks every include (stage_includes.cmake) and fails on one that goes backwards, naming
# the file, so the stages stay a pipeline (docs/ARCHITECTURE.md, "Stages").
#
#   formats (../formats) -> core -> robot -> collision -> ik -> capture -> hn -> balance -> eval
#   -> retarget -> report -> pipeline -> batch -> character -> cli (../cli)

set(MIMIC_STAGE_ORDER formats)  # formats/ is the first stage, defined in ../CMakeLists.txt

# mimic_stage(NAME [EXTRA_SOURCES ...] [DEPENDS stage ...] [PRIVATE_LIBS target ...]): the library
# mimic_NAME from src/NAME/*.cpp, linking mimic_DEP for each stage it uses.
function(mimic_stage name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "EXTRA_SOURCES;DEPENDS;PRIVATE_LIBS")
  foreach(dep ${arg_DEPENDS})
    if(NOT dep IN_LIST MIMIC_STAGE_ORDER)
      message(FATAL_ERROR "stage ${name} depends on ${dep}, which is not an earlier stage")
    endif()
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(mimic_${name} STATIC ${sources} ${arg_EXTRA_SOURCES})
  target_include_directories(mimic_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  set(deps)
  foreach(dep ${arg_DEPENDS})
    list(APPEND deps mimic_${dep})
  endforeach()
  target_link_libraries(mimic_${name} PUBLIC ${deps} Eigen3::Eigen PRIVATE ${arg_PRIVATE_LIBS} mimic_warnings)
  add_dependencies(mimic_${name} mimic_stage_includes)
  set(MIMIC_STAGE_ORDER ${MIMIC_STAGE_ORDER} ${name} PARENT_SCOPE)
endfunction()

# The include check runs before any stage compiles and again whenever a source changes.
file(GLOB_RECURSE MIMIC_CHECKED_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
     ${PROJECT_SOURCE_DIR}/formats/*.cpp ${PROJECT_SOURCE_DIR}/formats/*.hpp
     ${PROJECT_SOURCE_DIR}/cli/*.cpp ${PROJECT_SOURCE_DIR}/cli/*.hpp)
set(MIMIC_STAGES formats core robot collision ik capture hn balance eval retarget report pipeline batch character cli)
string(REPLACE ";" "," MIMIC_STAGES_ARG "${MIMIC_STAGES}")
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/stage_includes.stamp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSTAGES=${MIMIC_STAGES_ARG}
          -DSTAMP=${PROJECT_BINARY_DIR}/stage_includes.stamp -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_includes.cmake
  DEPENDS ${MIMIC_CHECKED_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/stage_includes.cmake
  COMMENT "Checking that every include goes to an earlier pipeline stage" VERBATIM)
add_custom_target(mimic_stage_includes DEPENDS ${PROJECT_BINARY_DIR}/stage_includes.stamp)
add_dependencies(mimic_formats mimic_stage_includes)

mimic_stage(core EXTRA_SOURCES ${MIMIC_EMBEDDED_CPP} DEPENDS formats)
target_link_libraries(mimic_core PUBLIC nlohmann_json::nlohmann_json)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/source_paths.cpp PROPERTIES
                            COMPILE_DEFINITIONS MIMIC_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
mimic_stage(robot DEPENDS core formats PRIVATE_LIBS PkgConfig::URDFDOM)
mimic_stage(collision DEPENDS robot formats PRIVATE_LIBS assimp::assimp)
mimic_stage(ik DEPENDS robot)
mimic_stage(capture DEPENDS formats)
mimic_stage(hn DEPENDS capture core formats)
mimic_stage(balance DEPENDS formats hn robot)
mimic_stage(eval DEPENDS hn ik robot)
mimic_stage(retarget DEPENDS balance collision core eval formats hn ik robot)
mimic_stage(report DEPENDS eval formats)
mimic_stage(pipeline DEPENDS balance core eval formats hn report retarget robot)
mimic_stage(batch DEPENDS capture formats hn pipeline robot)
mimic_stage(character DEPENDS core formats hn pipeline)

# Everything, for the command and the tests.
add_library(mimic_library INTERFACE)
target_link_libraries(mimic_library INTERFACE mimic_character mimic_batch mimic_pipeline mimic_report mimic_retarget
                                              mimic_eval mimic_balance mimic_hn mimic_capture mimic_ik mimic_collision
                                              mimic_robot mimic_core mimic_formats)

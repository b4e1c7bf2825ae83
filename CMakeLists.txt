cmake_minimum_required(VERSION 3.25)
project(adsx VERSION 0.1.0 LANGUAGES CXX)

# adsx: cross-validation harness for the ambient/diffuse/specular lighting model.
# One target per module; the dependency arrows of docs/architecture.md are the
# target_link_libraries of each module's CMakeLists.txt.

option(ADSX_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(ADSX_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(ADSX_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(ADSX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ADSX_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The adsx binary lands at build/adsx, the path README.md uses.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian's OpenImageIO 2.4 config lists /usr/include/opencv4 as an include directory
# without depending on OpenCV's headers; drop that one entry instead of pulling OpenCV in.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_includes EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
# Canonical images (src/image) are read and written with OpenEXR and libpng directly;
# OpenImageIO is only linked into the plugin src/image builds (image/oiio_plugin.h).
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

# Flags every adsx translation unit shares. GLM macros live here, never in a header,
# so that every translation unit agrees on them.
add_library(adsx_config INTERFACE)
target_compile_features(adsx_config INTERFACE cxx_std_17)
target_compile_definitions(adsx_config INTERFACE
  GLM_FORCE_EXPLICIT_CTOR GLM_FORCE_XYZW_ONLY GLM_FORCE_CTOR_INIT
  ADSX_VERSION="${PROJECT_VERSION}")
target_compile_options(adsx_config INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow
  # Bit-identical outputs: no contraction of a*b+c into FMA, no fast-math.
  -ffp-contract=off -fno-fast-math
  $<$<BOOL:${ADSX_WERROR}>:-Werror>)
if(ADSX_SANITIZE)
  target_compile_options(adsx_config INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(adsx_config INTERFACE -fsanitize=address,undefined)
endif()

# adsx_module_headers(target prefix): `target` exports its own folder and nothing else,
# as "<prefix>/x.h" ("geometry/torus.h", "exporters/povray/writer.h"). The folder is
# linked into build/include/<target>/<prefix> and that directory is the target's include
# path, which travels with target_link_libraries: a module sees the headers of the
# modules it links and no others, so a forbidden include does not compile
# (tests/arrows/).
function(adsx_module_headers target prefix)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${prefix} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(REMOVE ${root}/${prefix})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${prefix} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()

if(ADSX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# adsx_add_unit_test(NAME module SOURCES ... LIBS ...): one GoogleTest binary per module,
# registered test by test, labelled "unit" and with the module's name.
# With ONE_PROCESS the binary is one CTest test instead (skipped when nothing failed and
# a test skipped): for tests that share an expensive set-up, a batch of external renders
# that would otherwise run once per test process. Every binary gets
# tests/unit/common/scratch.cpp (its files are removed after a passing run).
function(adsx_add_unit_test name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ADSX_BUILD_TESTS)
    return()
  endif()
  set(common ${PROJECT_SOURCE_DIR}/tests/unit/common)
  if(ARG_ONE_PROCESS)
    add_executable(${name} ${ARG_SOURCES} ${common}/scratch.cpp ${common}/one_process_main.cpp)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest adsx_config)
  else()
    add_executable(${name} ${ARG_SOURCES} ${common}/scratch.cpp)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main adsx_config)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  target_compile_definitions(${name} PRIVATE ADSX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label "unit.<module>": gtest_discover_tests (CMake 3.25) splits a label list
  # into separate properties, and ctest -L takes a regex, so both "-L unit" and
  # "-L <module>" select these tests.
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "unit.${ARG_LABEL}" SKIP_RETURN_CODE 77)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "unit.${ARG_LABEL}" DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(src/core)
add_subdirectory(src/json)
add_subdirectory(src/geometry)
add_subdirectory(src/shading)
add_subdirectory(src/scene)
add_subdirectory(src/image)
add_subdirectory(src/render)
add_subdirectory(src/compare)
add_subdirectory(src/diagnosis)
add_subdirectory(exporters)
add_subdirectory(src/backends)
add_subdirectory(src/suite)
add_subdirectory(src/accuracy)
add_subdirectory(src/grade)
add_subdirectory(src/cli)
# The examples of a user's own renderer (docs/own-renderer.md), run by the tests.
add_subdirectory(examples/tracer)
# cmake --install and the Debian package (docs/install.md).
include(cmake/install.cmake)
if(ADSX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ADSX_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# An example of a user's renderer: a small ray tracer of triangle meshes that reads the
# scene adsx writes ({scene}) and the mesh ({mesh}), shades the ADS model and writes an
# 8-bit sRGB PNG. It knows nothing of adsx's code: GLM, nlohmann's JSON and libpng only.
# Built into <build>/examples/ (tracer.json names it there); also builds on its own:
#   cmake -S examples/tracer -B /tmp/tracer && cmake --build /tmp/tracer
cmake_minimum_required(VERSION 3.16)
if(NOT PROJECT_NAME)
  project(adsx_example_tracer CXX)
  find_package(glm CONFIG REQUIRED)
  find_package(nlohmann_json CONFIG REQUIRED)
  find_package(PNG REQUIRED)
endif()
add_executable(adsx-tracer tracer.cpp)
target_compile_features(adsx-tracer PRIVATE cxx_std_17)
target_link_libraries(adsx-tracer PRIVATE glm::glm nlohmann_json::nlohmann_json PNG::PNG)
set_target_properties(adsx-tracer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)

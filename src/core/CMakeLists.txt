add_library(adsx_core STATIC transform.cpp files.cpp isa.cpp own_files.cpp)
# own_files.cpp: a binary in this build tree finds its data in this source tree.
set_source_files_properties(own_files.cpp PROPERTIES COMPILE_DEFINITIONS
  "ADSX_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";ADSX_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
adsx_module_headers(adsx_core core)
target_link_libraries(adsx_core PUBLIC glm::glm adsx_config)
# The AVX variants of geometry and render are built on x86-64 only (core/isa.h).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(adsx_core PUBLIC ADSX_BUILD_AVX_VARIANTS)
endif()

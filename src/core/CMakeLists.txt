add_library(adsx_core STATIC transform.cpp files.cpp isa.cpp)
adsx_module_headers(adsx_core core)
target_link_libraries(adsx_core PUBLIC glm::glm adsx_config)
# The AVX variants of geometry and render are built on x86-64 only (core/isa.h).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(adsx_core PUBLIC ADSX_BUILD_AVX_VARIANTS)
endif()

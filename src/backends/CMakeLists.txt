# The backend registry (registry.h): every backend behind one interface, created by name.
# Each exporters/<backend>/ folder appends its library to the global property
# ADSX_BACKEND_LIBRARIES, so adding a backend changes nothing here.
add_library(adsx_backends STATIC registry.cpp reference_backend.cpp)
adsx_module_headers(adsx_backends backends)
get_property(backend_libraries GLOBAL PROPERTY ADSX_BACKEND_LIBRARIES)
target_link_libraries(adsx_backends PUBLIC adsx_exporters_common ${backend_libraries}
                      PRIVATE adsx_render adsx_config)

# One folder per backend (plus common/): each adds its library to the registry's
# ADSX_BACKEND_LIBRARIES (src/backends/CMakeLists.txt).
add_subdirectory(common)
file(GLOB backend_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS backend_dirs)
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT name STREQUAL "common" AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${name})
  endif()
endforeach()

# One source file per verb (verbs.h). A verb is compiled in when its file exists; the
# ADSX_VERB_<NAME> definitions tell main.cpp which ones to register.
file(GLOB verb_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(adsx ${verb_sources})
adsx_module_headers(adsx cli)
foreach(src IN LISTS verb_sources)
  get_filename_component(verb ${src} NAME_WE)
  string(TOUPPER ${verb} VERB)
  target_compile_definitions(adsx PRIVATE ADSX_VERB_${VERB})
endforeach()
target_link_libraries(adsx PRIVATE adsx_suite adsx_grade adsx_accuracy adsx_config CLI11::CLI11)

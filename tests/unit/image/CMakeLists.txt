adsx_add_unit_test(adsx_image_tests SOURCES image_test.cpp LIBS adsx_image LABEL image)
if(TARGET adsx_image_tests)
  target_compile_definitions(adsx_image_tests PRIVATE ADSX_OIIO_PLUGIN_FILE="$<TARGET_FILE:adsx_oiio>")
endif()
if(TARGET adsx_image_tests)
  # The tests write files adsx never writes (tiled, subsampled) with OpenEXR itself.
  target_link_libraries(adsx_image_tests PRIVATE OpenEXR::OpenEXR)
endif()

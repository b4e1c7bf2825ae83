add_library(adsx_compare STATIC compare.cpp)
target_link_libraries(adsx_compare PUBLIC adsx_core adsx_image PRIVATE OpenImageIO::OpenImageIO)

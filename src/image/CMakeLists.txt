add_library(adsx_image STATIC image_io.cpp)
target_link_libraries(adsx_image PUBLIC adsx_core PRIVATE OpenImageIO::OpenImageIO)

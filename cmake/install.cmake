# Installed layout (core/own_files.h reads it back; docs/install.md):
#   bin/adsx
#   lib/adsx/        the OpenImageIO plugin, the GL helper adsx-gl, the example tracer
#   share/adsx/      golden/ (the built-in suite, scenes, goldens), examples/, templates/
#   share/doc/adsx/  README.md and docs/
#   share/bash-completion/completions/adsx
# lib/adsx is fixed (not GNUInstallDirs' multiarch libdir): the binary finds it as
# ../lib/adsx from itself.

set(adsx_helper_dir lib/adsx)
install(TARGETS adsx RUNTIME DESTINATION bin)
install(TARGETS adsx_oiio LIBRARY DESTINATION ${adsx_helper_dir})
install(TARGETS adsx-tracer RUNTIME DESTINATION ${adsx_helper_dir})
if(TARGET adsx-gl)
  install(TARGETS adsx-gl RUNTIME DESTINATION ${adsx_helper_dir})
endif()

install(FILES golden/suite.json golden/examples.json DESTINATION share/adsx/golden)
install(DIRECTORY golden/scenes golden/images DESTINATION share/adsx/golden)
install(DIRECTORY examples/ DESTINATION share/adsx/examples PATTERN CMakeLists.txt EXCLUDE)
# Source permissions: the course template's autograder scripts stay executable.
install(DIRECTORY templates/ DESTINATION share/adsx/templates USE_SOURCE_PERMISSIONS)
install(FILES README.md DESTINATION share/doc/adsx)
install(DIRECTORY docs/ DESTINATION share/doc/adsx/docs)

# The example tracer's backend files name the program in the build tree
# (../../build/examples/adsx-tracer from examples/tracer/); installed, the same number of
# folders up from share/adsx/examples/... reaches share/adsx, and ../../lib/adsx from
# there the installed tracer.
install(CODE [[
  file(GLOB_RECURSE tracer_files "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/share/adsx/examples/tracer/*.json")
  foreach(f IN LISTS tracer_files)
    file(READ "${f}" text)
    string(REPLACE "build/examples/adsx-tracer" "../../lib/adsx/adsx-tracer" text "${text}")
    file(WRITE "${f}" "${text}")
  endforeach()
]])

# Bash completion, made by the binary from its own command line.
set(adsx_completion ${PROJECT_BINARY_DIR}/adsx.bash-completion)
add_custom_command(OUTPUT ${adsx_completion}
                   COMMAND adsx completion bash > ${adsx_completion}
                   DEPENDS adsx VERBATIM)
add_custom_target(adsx_completion ALL DEPENDS ${adsx_completion})
install(FILES ${adsx_completion} DESTINATION share/bash-completion/completions RENAME adsx)

# The Debian package: cpack -G DEB in the build folder (or the `package` target).
# Depends comes from dpkg-shlibdeps on the installed binaries (the libraries they link);
# the renderers adsx drives and Mesa's driver for the GL helper are Recommends.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME adsx)
set(CPACK_PACKAGE_VENDOR "adsx")
set(CPACK_PACKAGE_CONTACT "adsx maintainers <adsx@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "cross-validation harness for the ambient/diffuse/specular lighting model")
set(CPACK_PACKAGE_DESCRIPTION
    "adsx renders torus scenes with its own reference renderer and with POV-Ray, Blender, OpenGL or a user's renderer, and compares the ambient, diffuse and specular terms separately.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "povray, blender, libgl1-mesa-dri, libegl-mesa0")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium")
include(CPack)

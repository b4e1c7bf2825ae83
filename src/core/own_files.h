#pragma once
// Where adsx finds its own files: the ones a binary needs beside itself at run time.
//
// Two layouts, decided by where the running program is (/proc/self/exe):
//   build tree  the program sits in the build directory it was compiled for
//               (ADSX_BUILD_DIR): helpers beside it, data in the source tree
//               (ADSX_SOURCE_DIR);
//   installed   PREFIX/bin/adsx: helpers in PREFIX/lib/adsx/ (the OpenImageIO plugin,
//               the GL helper adsx-gl, the example tracer), data in PREFIX/share/adsx/
//               (golden/, examples/, templates/).
// An installed binary never looks into a build or source tree, so it keeps working
// when the tree is deleted, and a test of an installed copy proves that it does.
// Paths are absolute; "" means not found (the caller names what is missing).

#include <string>

namespace adsx {

// The folder of the running program ("" when /proc/self/exe cannot be read).
std::string program_dir();

// True when the running program is in the build tree it was compiled for.
bool running_from_build_tree();

// A helper file (an executable or a plugin) by its file name: beside the program, in
// its examples/ folder (the build tree's example tracer), or in ../lib/adsx/.
std::string own_helper(const std::string& file_name);

// The folder of adsx's data: the source tree for a build-tree binary, PREFIX/share/adsx
// for an installed one ("" when neither holds golden/suite.json).
std::string own_data_dir();

}  // namespace adsx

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
#include <vector>

namespace adsx {

// The folder of the running program ("" when /proc/self/exe cannot be read).
std::string program_dir();

// True when the running program is in the build tree it was compiled for.
bool running_from_build_tree();

// Where a helper file (an executable or a plugin) may be, in the order looked at:
// beside the program, in its examples/ folder (the build tree's example tracer), in
// ../lib/adsx/. Empty when the program's folder is unknown.
std::vector<std::string> own_helper_places(const std::string& file_name);
// The first of own_helper_places that exists.
std::string own_helper(const std::string& file_name);

// PREFIX/share/adsx for this program, whether or not it exists (for messages).
std::string installed_data_dir();
// The folder of adsx's data: the source tree for a build-tree binary, PREFIX/share/adsx
// for an installed one ("" when neither holds golden/suite.json).
std::string own_data_dir();

}  // namespace adsx

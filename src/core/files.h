#pragma once
// Reading a file whole, and writing files that appear whole or not at all.
//
// Writing: A file is written under a hidden temporary name
// in its own folder, ".tmp-<pid>-<name>" (hidden: no glob of *.exr or *.json sees it;
// the pid keeps two processes apart), then renamed over the final path, which is
// atomic within one file system: a reader sees the old file or the new one, and a
// killed writer leaves the old one intact. Errors are InputError naming the final path.
//
// Interrupted: once adsx's interrupt handler (exporters/common/process.h) has called
// mark_interrupted, before it ends the renderers it started, no write renames: what a
// killed renderer left behind is not a result, and an interrupted run leaves every
// file as the last finished run wrote it.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace adsx {

// The bytes of a file, or "" when it cannot be read (a log that a crashed process never
// wrote). An input whose absence or size is an error goes through json/strict.h's
// read_file_limited instead.
std::string read_text_file(const std::string& path);

// ".tmp-<pid>-<name>" next to final_path.
std::string temporary_name(const std::string& final_path);
// Whether a file name is one temporary_name makes (a leftover of a killed writer).
bool is_temporary_name(const std::string& file_name);

// Set once, by the interrupt handler; read by write_atomically and long loops that stop.
void mark_interrupted();
bool interrupted();

// Called between the write and the rename (tests inject a crash there).
using BeforeRename = std::function<void(const std::string& temporary, const std::string& final_path)>;

// write(temporary) writes the whole file (throwing on failure); then before_rename, if
// set, and the rename. Whatever fails removes the temporary and rethrows; a failed
// rename is an InputError "<final_path>: cannot write: <reason>"; after mark_interrupted
// an InputError "<final_path>: not written: adsx was interrupted".
void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string& temporary)>& write,
                      const BeforeRename& before_rename = nullptr);

// Files with the same bytes in several folders (a suite's reference image and its
// thumbnails, in every unit compared with that reference): the first make() of a name
// writes its file; every later one hard-links that file to its own path (through a
// temporary name and a rename, so the path is never half made), or writes a copy where
// the link fails. Thread-safe; a write that throws is tried again by the next make().
class SharedFiles {
 public:
  using Write = std::function<void(const std::string& path)>;
  void make(const std::string& name, const std::string& path, const Write& write);

 private:
  struct Entry {
    std::once_flag once;
    std::string path;  // where the first make() wrote it
  };
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry>> entries_;
};

}  // namespace adsx

// Reading and writing files whole (files.h).

#include "core/files.h"

#include "core/error.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace adsx {

namespace fs = std::filesystem;

namespace {
constexpr char prefix[] = ".tmp-";
// Sequentially consistent: the handler sets it before it kills a renderer, so a thread
// that saw a killed renderer sees it set.
std::atomic<bool> interrupted_flag{false};
}  // namespace

void mark_interrupted() { interrupted_flag = true; }
bool interrupted() { return interrupted_flag; }

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  // Straight into the string at the size the file has (a page's results are tens of
  // megabytes: a stream in between copied them twice), then whatever that size did not
  // promise (a file still growing, a pipe).
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  std::string bytes(ec ? 0 : static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk), in.gcount() > 0) bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
  return bytes;
}

std::string temporary_name(const std::string& final_path) {
  const fs::path p(final_path);
  return (p.parent_path() / (prefix + std::to_string(::getpid()) + "-" + p.filename().string())).string();
}

bool is_temporary_name(const std::string& file_name) { return file_name.rfind(prefix, 0) == 0; }

void write_atomically(const std::string& final_path,
                      const std::function<void(const std::string& temporary)>& write,
                      const BeforeRename& before_rename) {
  const std::string temporary = temporary_name(final_path);
  const auto remove_temporary = [&] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  try {
    write(temporary);
    if (before_rename) before_rename(temporary, final_path);
  } catch (...) {
    remove_temporary();
    throw;
  }
  if (interrupted()) {
    remove_temporary();
    throw InputError(final_path + ": not written: adsx was interrupted");
  }
  std::error_code ec;
  fs::rename(temporary, final_path, ec);
  if (ec) {
    remove_temporary();
    throw InputError(final_path + ": cannot write: " + ec.message());
  }
}

void SharedFiles::make(const std::string& name, const std::string& path, const Write& write) {
  Entry* entry = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<Entry>& slot = entries_[name];
    if (!slot) slot = std::make_unique<Entry>();
    entry = slot.get();
  }
  std::call_once(entry->once, [&] {
    write(path);
    entry->path = path;
  });
  if (entry->path == path) return;
  if (interrupted()) throw InputError(path + ": not written: adsx was interrupted");
  const std::string temporary = temporary_name(path);
  std::error_code ec;
  fs::remove(temporary, ec);
  fs::create_hard_link(entry->path, temporary, ec);
  if (!ec) fs::rename(temporary, path, ec);
  if (!ec) return;
  fs::remove(temporary, ec);
  write(path);  // another file system, or links refused: a copy of its own
}

}  // namespace adsx

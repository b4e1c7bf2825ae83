#pragma once
// Running a user's renderer under bubblewrap (docs/security.md): no network (a network
// namespace of its own, loopback only), its own PID namespace (everything in it dies with
// it and with adsx), uid/gid 65534 without capabilities, a read-only view of the system
// (/usr, /bin, /lib*, /etc) and of the renderer's own folders, a private /tmp, and only
// its scratch directory writable. Folders adsx must keep from it (the suite's golden
// images, adsx's output folder, adsx's data) are covered by an empty tmpfs where they lie
// beneath a folder it sees (its own, /usr, /etc).

#include <string>
#include <vector>

namespace adsx {

struct SandboxView {
  std::string scratch;                // writable, its working directory
  std::vector<std::string> readable;  // the renderer's own folders, read-only
  std::vector<std::string> hidden;    // never visible from inside
};

// The PATH inside the sandbox: only the system's folders are there.
const char* sandbox_path_list();

// The bwrap program, or an ExternalError naming the package when it is not installed.
std::string find_bwrap();

// bwrap and its arguments in front of `command` (absolute paths, unchanged inside).
std::vector<std::string> sandboxed_command(const std::vector<std::string>& command, const SandboxView& view);

// The view of a backend file's renderer working in `scratch`: `readable` (its own
// folders) read-only; hidden, `hidden` (what adsx was told of), the goldens of the suite
// `backend_folder` lies in, adsx's own files, and every parent of the scratch folder
// (adsx's output).
SandboxView renderer_view(const std::string& scratch, const std::vector<std::string>& readable,
                          const std::string& backend_folder, const std::vector<std::string>& hidden);

// What of adsx a renderer must never see: its data folder (goldens, and the examples
// and templates that hold sample solutions), the adsx program itself and its helpers'
// folder (the example tracer among them: a renderer that runs them renders the
// reference, not its own image), and the same of any adsx installed in /usr or
// /usr/local.
std::vector<std::string> adsx_own_files();

// The folder of the nearest golden/suite.json at or above `folder`, with its images
// ("" when there is none): the goldens a renderer inside a suite's folder must not see.
std::string nearest_golden_folder(const std::string& folder);

}  // namespace adsx

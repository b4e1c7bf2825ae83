// The DevTools protocol over a pipe (devtools.h).

#include "exporters/webgl/devtools.h"

#include "core/error.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace adsx {

using json = nlohmann::json;

DevtoolsPipe::DevtoolsPipe(int write_fd, int read_fd, Clock::time_point deadline, EventHandler on_event)
    : write_fd_(write_fd), read_fd_(read_fd), deadline_(deadline), on_event_(std::move(on_event)) {}

DevtoolsPipe::~DevtoolsPipe() {
  close(write_fd_);
  close(read_fd_);
}

namespace {

// Writes all of `bytes`; false when the reader has gone. SIGPIPE, which a write to a
// closed pipe raises in the writing thread, is blocked there and taken back.
bool write_all(int fd, const std::string& bytes) {
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  bool ok = true;
  for (std::size_t at = 0; ok && at < bytes.size();) {
    const ssize_t n = write(fd, bytes.data() + at, bytes.size() - at);
    if (n > 0) at += static_cast<std::size_t>(n);
    else ok = n < 0 && errno == EINTR;
  }
  if (!ok) {
    const timespec now{0, 0};
    sigtimedwait(&pipe_signal, nullptr, &now);  // the pending SIGPIPE, if any
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

int DevtoolsPipe::send_message(const std::string& method, const json& params, const std::string& session) {
  const int id = next_id_++;
  json message = {{"id", id}, {"method", method}, {"params", params}};
  if (!session.empty()) message["sessionId"] = session;
  std::string bytes = message.dump();
  bytes.push_back('\0');
  if (!write_all(write_fd_, bytes)) throw ExternalError("DevTools " + method + ": the browser closed its pipe");
  return id;
}

void DevtoolsPipe::send(const std::string& method, const json& params) { send_message(method, params, ""); }

json DevtoolsPipe::next_message(const std::string& what) {
  for (;;) {
    const std::size_t end = buffer_.find('\0', scanned_);
    scanned_ = end == std::string::npos ? buffer_.size() : 0;  // a long message is scanned once
    if (end != std::string::npos) {
      const std::string text = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      json message = json::parse(text, nullptr, false);
      if (message.is_discarded() || !message.is_object())
        throw ExternalError("DevTools " + what + ": the browser sent a message that is not a JSON object");
      return message;
    }
    if (buffer_.size() > max_message_bytes)
      throw ExternalError("DevTools " + what + ": a message larger than " + std::to_string(max_message_bytes >> 20) + " MiB");
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
    if (left <= 0) {
      timed_out_ = true;
      throw ExternalError("DevTools " + what + ": no answer before the time limit");
    }
    pollfd p{read_fd_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) throw ExternalError("DevTools " + what + ": " + std::strerror(errno));
    if (ready <= 0) continue;
    char chunk[1 << 16];
    const ssize_t n = read(read_fd_, chunk, sizeof chunk);
    if (n == 0) throw ExternalError("DevTools " + what + ": the browser closed its pipe");
    if (n < 0 && errno != EINTR && errno != EAGAIN) throw ExternalError("DevTools " + what + ": " + std::strerror(errno));
    if (n > 0) buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

json DevtoolsPipe::call(const std::string& method, const json& params, const std::string& session) {
  const int id = send_message(method, params, session);
  for (;;) {
    json message = next_message(method);
    if (!message.contains("id")) {
      if (on_event_) on_event_(message);
      continue;
    }
    if (message["id"] != id) continue;  // the answer to a send() that did not wait
    if (message.contains("error")) {
      const json& e = message["error"];
      const std::string text = e.contains("message") && e["message"].is_string() ? e["message"].get<std::string>() : e.dump();
      throw ExternalError("DevTools " + method + ": " + text);
    }
    return message.contains("result") ? message["result"] : json::object();
  }
}

void DevtoolsPipe::wait_until(const std::function<bool()>& done, const std::string& what) {
  while (!done()) {
    json message = next_message(what);
    if (!message.contains("id") && on_event_) on_event_(message);
  }
}

}  // namespace adsx

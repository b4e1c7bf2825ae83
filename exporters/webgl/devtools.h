#pragma once
// The Chrome DevTools protocol over --remote-debugging-pipe, as the webgl runner speaks
// it (runner.h). Conventions:
// - The browser reads commands on its descriptor 3 and writes answers and events on its
//   descriptor 4; every message is one JSON object followed by a NUL byte.
// - A DevtoolsPipe owns adsx's two ends; one thread uses it at a time. call() sends {id, method, params[, sessionId]}
//   and returns the "result" of the answer with that id; every event read meanwhile goes
//   to the handler. No read waits past the deadline.
// - Errors are ExternalError naming the method and what happened: the browser closed
//   the pipe, the deadline passed (timed_out() then says so), the answer is an error, a
//   message is not JSON or is larger than max_message_bytes.
// - A write to a browser that has gone is an error, never SIGPIPE.

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <string>

namespace adsx {

class DevtoolsPipe {
 public:
  using Clock = std::chrono::steady_clock;
  using EventHandler = std::function<void(const nlohmann::json& event)>;
  // Results come as files, not messages: anything larger is not the protocol.
  static constexpr std::size_t max_message_bytes = std::size_t{64} << 20;

  DevtoolsPipe(int write_fd, int read_fd, Clock::time_point deadline, EventHandler on_event);
  ~DevtoolsPipe();
  DevtoolsPipe(const DevtoolsPipe&) = delete;
  DevtoolsPipe& operator=(const DevtoolsPipe&) = delete;

  nlohmann::json call(const std::string& method, const nlohmann::json& params = nlohmann::json::object(),
                      const std::string& session = "");
  // Sends without waiting for the answer (Browser.close, whose answer may never come).
  void send(const std::string& method, const nlohmann::json& params = nlohmann::json::object());
  // Reads events until done() holds (checked after each); `what` names the wait in errors.
  void wait_until(const std::function<bool()>& done, const std::string& what);
  bool timed_out() const { return timed_out_; }
  // A browser that serves one page after another: each page's own limit and events.
  void set_deadline(Clock::time_point deadline) {
    deadline_ = deadline;
    timed_out_ = false;
  }
  void set_handler(EventHandler on_event) { on_event_ = std::move(on_event); }

 private:
  int send_message(const std::string& method, const nlohmann::json& params, const std::string& session);
  nlohmann::json next_message(const std::string& what);

  int write_fd_, read_fd_;
  Clock::time_point deadline_;
  EventHandler on_event_;
  int next_id_ = 1;
  std::string buffer_;
  std::size_t scanned_ = 0;  // buffer_ holds no NUL before this
  bool timed_out_ = false;
};

}  // namespace adsx

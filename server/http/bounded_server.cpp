// SPDX-License-Identifier: MIT
#include "http/bounded_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "http/problem_details.hpp"

namespace rollsim::server {
namespace {

using Clock = std::chrono::steady_clock;

// Threads beyond max_connections, which answer the connections refused by a bound: a refusal
// takes a moment, so that a flood of them still leaves these free.
constexpr std::size_t kRefusalThreads = 8;
// httplib listens with a backlog of 5: a burst of connections beyond it would wait for the
// client's SYN to be sent again, a second later.
constexpr int kListenBacklog = 128;
// How long a closing connection reads what the client still sends, so that the answer is not
// lost to a reset (a close with unread input resets the connection).
constexpr auto kLinger = std::chrono::milliseconds(200);
// How often a wait looks whether the server is stopping.
constexpr auto kStopCheck = std::chrono::milliseconds(100);

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

void endpoint(const sockaddr_storage& address, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = "";
  port = 0;
  if (address.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(address);
    inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(address);
    inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  }
  ip = text;
}

template <typename Get>
void endpoint_of(socket_t sock, Get get, std::string& ip, int& port) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (get(sock, reinterpret_cast<sockaddr*>(&address), &length) != 0) address.ss_family = 0;
  endpoint(address, ip, port);
}

enum class Wait { ready, timeout, stopping };

// A connection read with a deadline for the request's head and a time-out for each pause in
// its body. After a time-out what httplib would answer is dropped: the 408 goes instead.
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock,
                 const std::atomic<socket_t>& listener,
                 Clock::duration body_pause,
                 Clock::duration write_pause)
      : sock_(sock), listener_(listener), body_pause_(body_pause), write_pause_(write_pause) {}

  void expect_head(Clock::duration within) {
    deadline_ = Clock::now() + within;
    in_body_ = false;
    received_ = 0;
  }
  void expect_body() { in_body_ = true; }
  bool timed_out() const { return timed_out_; }
  bool in_body() const { return in_body_; }
  // Whether any of the request arrived.
  bool received() const { return received_ > 0; }

  bool is_readable() const override {
    return begin_ < end_ || wait(POLLIN, read_deadline()) == Wait::ready;
  }
  bool is_writable() const override {
    return wait(POLLOUT, Clock::now() + write_pause_) == Wait::ready;
  }

  ssize_t read(char* ptr, std::size_t size) override {
    if (begin_ == end_) {
      const Wait w = wait(POLLIN, read_deadline());
      if (w != Wait::ready) {
        timed_out_ = w == Wait::timeout;
        return -1;
      }
      const ssize_t n = recv(sock_, buffer_, sizeof buffer_, MSG_DONTWAIT);
      if (n <= 0) return n;
      begin_ = 0;
      end_ = static_cast<std::size_t>(n);
      received_ += end_;
    }
    const std::size_t n = std::min(size, end_ - begin_);
    std::memcpy(ptr, buffer_ + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, std::size_t size) override {
    if (timed_out_) return static_cast<ssize_t>(size);
    std::size_t sent = 0;
    while (sent < size) {
      if (wait(POLLOUT, Clock::now() + write_pause_) != Wait::ready) break;
      const ssize_t n = send(sock_, ptr + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    return sent > 0 ? static_cast<ssize_t>(sent) : -1;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    endpoint_of(sock_, getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    endpoint_of(sock_, getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  Clock::time_point read_deadline() const {
    return in_body_ ? Clock::now() + body_pause_ : deadline_;
  }

  // Waits for `events` until `until`, in slices, so that a stopping server is not held up.
  Wait wait(short events, Clock::time_point until) const {
    for (;;) {
      if (listener_ == INVALID_SOCKET) return Wait::stopping;
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero()) return Wait::timeout;
      pollfd p{sock_, events, 0};
      const auto slice = std::min<Clock::duration>(left, kStopCheck);
      const int ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(slice).count());
      const int r = poll(&p, 1, ms);
      // A hang-up or an error is ready too: the read or write that follows says which.
      if (r > 0 || (r < 0 && errno != EINTR)) return Wait::ready;
    }
  }

  socket_t sock_;
  const std::atomic<socket_t>& listener_;
  Clock::duration body_pause_;
  Clock::duration write_pause_;
  Clock::time_point deadline_{};
  bool in_body_ = false;
  bool timed_out_ = false;
  std::size_t received_ = 0;
  char buffer_[4096];
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

const char* reason(int status) {
  switch (status) {
    case 408:
      return "Request Timeout";
    case 429:
      return "Too Many Requests";
    default:
      return "Service Unavailable";
  }
}

// Answers `status` with problem details, outside httplib, and says Connection: close.
void answer(socket_t sock, int status, const std::string& detail) {
  httplib::Response res;
  send_problem(res, ApiError(status, reason(status), detail));
  std::string text = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
                     "\r\nContent-Type: application/problem+json\r\nContent-Length: " +
                     std::to_string(res.body.size()) + "\r\nConnection: close\r\n" +
                     (status == 408 ? "" : "Retry-After: 1\r\n") + "\r\n" + res.body;
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = send(sock, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
}

// Ends the connection: our side first, then what the client still sends is read for a moment,
// so that the close resets nothing it has yet to read.
void close_connection(socket_t sock) {
  shutdown(sock, SHUT_WR);
  const Clock::time_point until = Clock::now() + kLinger;
  char sink[4096];
  for (Clock::time_point now = Clock::now(); now < until; now = Clock::now()) {
    pollfd p{sock, POLLIN, 0};
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(until - now).count();
    if (poll(&p, 1, static_cast<int>(ms)) <= 0) break;
    if (recv(sock, sink, sizeof sink, MSG_DONTWAIT) <= 0) break;
  }
  close(sock);
}

}  // namespace

BoundedServer::BoundedServer(const ServerOptions& options) : options_(options) {
  const std::size_t threads = static_cast<std::size_t>(options.max_connections) + kRefusalThreads;
  new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
}

int BoundedServer::bind(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  // Listening again on a listening socket changes its backlog (Linux, the BSDs).
  if (bound > 0 && ::listen(svr_sock_, kListenBacklog) != 0) return -1;
  return bound;
}

bool BoundedServer::admit(const std::string& client, int& status, std::string& detail) {
  const std::lock_guard<std::mutex> lock(mutex_);
  int& of_client = open_by_client_[client];
  if (open_ >= options_.max_connections) {
    status = 503;
    detail = "the server has " + std::to_string(open_) +
             " connections open, the most it serves at once (--max-connections); try again";
  } else if (of_client >= options_.max_connections_per_client) {
    status = 429;
    detail = client + " has " + std::to_string(of_client) +
             " connections open, the most one client may have (--max-connections-per-client)";
  } else {
    ++open_;
    ++of_client;
    return true;
  }
  if (of_client == 0) open_by_client_.erase(client);
  return false;
}

void BoundedServer::release(const std::string& client) {
  const std::lock_guard<std::mutex> lock(mutex_);
  --open_;
  if (--open_by_client_[client] == 0) open_by_client_.erase(client);
}

bool BoundedServer::process_and_close_socket(socket_t sock) {
  std::string client;
  int client_port = 0;
  endpoint_of(sock, getpeername, client, client_port);
  int status = 0;
  std::string detail;
  bool ok = false;
  if (admit(client, status, detail)) {
    ok = serve(sock);
    // Before the lingering close: the client, which sees the end of the answer, may come again.
    release(client);
  } else {
    answer(sock, status, detail);
  }
  close_connection(sock);
  return ok;
}

bool BoundedServer::serve(socket_t sock) {
  DeadlineStream stream(
      sock,
      svr_sock_,
      seconds(options_.read_timeout_s),
      std::chrono::seconds(write_timeout_sec_) + std::chrono::microseconds(write_timeout_usec_));
  bool ok = true;
  // As httplib's own loop: at most keep_alive_max_count_ requests on one connection.
  for (std::size_t left = keep_alive_max_count_; left > 0 && svr_sock_ != INVALID_SOCKET; --left) {
    stream.expect_head(seconds(options_.header_timeout_s));
    bool closed = false;
    ok = process_request(
        stream, left == 1, closed, [&stream](httplib::Request&) { stream.expect_body(); });
    if (stream.timed_out()) {
      // A connection idle between requests just ends; one with half a request is told.
      if (stream.received()) {
        answer(sock,
               408,
               stream.in_body() ? "the request body paused longer than --read-timeout"
                                : "the request's headers did not arrive within --header-timeout");
      }
      return false;
    }
    if (!ok || closed) break;
  }
  return ok;
}

}  // namespace rollsim::server

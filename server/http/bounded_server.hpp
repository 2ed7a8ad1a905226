// SPDX-License-Identifier: MIT
// cpp-httplib's server with its connections bounded. httplib 0.11 reads a request's headers
// with a time-out for each read only, so a client that sends a byte every second holds a
// thread of the fixed pool for as long as it likes, and a few dozen such clients leave none for
// anyone else. This server reads every connection through a stream of its own: the request
// line and headers must arrive within options.header_timeout_s (of the connection, or of the
// previous answer on a kept-alive one), a body may pause at most options.read_timeout_s, and a
// request that does not make it gets a 408 and its connection closed. It serves at most
// options.max_connections connections at once and options.max_connections_per_client from one
// address, and answers the others at once (503 and 429, problem details) on threads kept for
// that.
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "http/httplib.hpp"
#include "http/server_options.hpp"

namespace rollsim::server {

class BoundedServer : public httplib::Server {
 public:
  explicit BoundedServer(const ServerOptions& options);

  // Binds host:port (0: any free port); returns the port, or -1 if it cannot.
  int bind(const std::string& host, int port);

 private:
  bool process_and_close_socket(socket_t sock) override;
  // Serves the requests of an admitted connection, as httplib would but for the time-outs.
  bool serve(socket_t sock);
  // Counts the connection of `client` in; false (and counts nothing) beyond a bound, with the
  // answer to give in `status` and `detail`.
  bool admit(const std::string& client, int& status, std::string& detail);
  void release(const std::string& client);

  const ServerOptions& options_;
  std::mutex mutex_;
  int open_ = 0;
  std::map<std::string, int> open_by_client_;
};

}  // namespace rollsim::server

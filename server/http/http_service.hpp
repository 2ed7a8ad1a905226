// SPDX-License-Identifier: MIT
// The REST API under /api/ and the page at /, on cpp-httplib: the routes of every resource
// (http/routes/) in one table (route_table.hpp). Every handler opens its own database
// connection.
#pragma once

#include <memory>

#include "http/server_options.hpp"

namespace rollsim::server {

class HttpService {
 public:
  explicit HttpService(const ServerOptions& options);
  ~HttpService();
  HttpService(const HttpService&) = delete;
  HttpService& operator=(const HttpService&) = delete;

  // Binds options.bind:options.port (0: any free port); returns the port. Throws if it cannot.
  int bind();
  // Serves until stop(); call from a thread of its own.
  void listen();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rollsim::server

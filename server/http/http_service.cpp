// SPDX-License-Identifier: MIT
#include "http/http_service.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

#include "http/bounded_server.hpp"
#include "http/route_table.hpp"
#include "http/routes/routes.hpp"

namespace rollsim::server {

struct HttpService::Impl {
  explicit Impl(const ServerOptions& o) : options(o) {}

  ServerOptions options;
  std::atomic<bool> stopping{false};
  RouteTable routes;
  BoundedServer http{options};
};

HttpService::HttpService(const ServerOptions& options) : impl_(std::make_unique<Impl>(options)) {
  impl_->options.validate();
  const RouteContext context{impl_->options, impl_->stopping};
  add_page_routes(impl_->routes, context);
  add_study_routes(impl_->routes, context);
  add_run_routes(impl_->routes, context);
  add_outcome_routes(impl_->routes, context);
  add_event_routes(impl_->routes, context);
  add_database_routes(impl_->routes, context);
  add_worker_routes(impl_->routes, context);
  add_admin_routes(impl_->routes, context);
  add_executor_routes(impl_->routes, context);
  serve(impl_->http, impl_->routes, impl_->options);
}

HttpService::~HttpService() = default;

int HttpService::bind() {
  const int port = impl_->http.bind(impl_->options.bind, impl_->options.port);
  if (port <= 0) {
    throw std::runtime_error("cannot listen on " + impl_->options.bind + ":" +
                             std::to_string(impl_->options.port));
  }
  return port;
}

void HttpService::listen() { impl_->http.listen_after_bind(); }

void HttpService::stop() {
  impl_->stopping = true;
  impl_->http.stop();
}

}  // namespace rollsim::server

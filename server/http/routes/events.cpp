// SPDX-License-Identifier: MIT
// The event sequence (submissions, starts, progress, checkpoints, ends, lease expiries): polled,
// or followed as Server-Sent Events whose ids are the events'.
#include "store/events.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

std::string sse_frame(const Event& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + dump_text(to_json(e)) +
         "\n\n";
}

std::int64_t after_of(const httplib::Request& req) {
  return int_param(req, "after", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
}

constexpr int kMaxLimit = 1000;
constexpr int kDefaultLimit = 200;

// after, study_id and run_id: the selection both the poll and the stream take.
std::vector<QueryParameter> selection_parameters() {
  return {{"after", oas::integer(0), "Only events with a greater id (0 unless given)"},
          {"study_id", oas::integer(1), "Of this study only"},
          {"run_id", oas::integer(1), "Of this run only"}};
}

}  // namespace

void add_event_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/events",
       "Events after an id (polling; the same data as the stream)",
       [] {
         std::vector<QueryParameter> query = selection_parameters();
         json limit = oas::integer(1, kMaxLimit);
         limit["default"] = kDefaultLimit;
         query.push_back({"limit", limit, "At most this many events"});
         return query;
       }(),
       {{"responses",
         {{"200",
           oas::json_response(
               "The events, ids ascending, and the last id (after when there are none)",
               oas::object(
                   {{"events", oas::array(oas::ref("Event"))}, {"last_event_id", oas::integer(0)}},
                   {"events", "last_event_id"},
                   true))}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         const std::int64_t after = after_of(req);
         const int limit =
             static_cast<int>(int_param(req, "limit", 1, kMaxLimit).value_or(kDefaultLimit));
         auto d = context.db();
         json items = json::array();
         std::int64_t last = after;
         for (const Event& e :
              events_after(*d, after, limit, id_param(req, "study_id"), id_param(req, "run_id"))) {
           items.push_back(to_json(e));
           last = e.id;
         }
         send_json(res, {{"events", items}, {"last_event_id", last}});
       }});
  const auto streams = std::make_shared<std::atomic<int>>(0);
  routes.push_back(
      {"GET",
       "/api/events/stream",
       "Server-Sent Events with id: from the event sequence; Last-Event-ID (or after) replays",
       selection_parameters(),
       {{"parameters",
         {oas::header("Last-Event-ID",
                      {{"type", "string"}, {"pattern", "^-?[0-9]+$"}},
                      "The id of the last event seen, as a reconnecting EventSource sends it: "
                      "replays from there (instead of after)",
                      false)}},
        {"responses",
         {{"200",
           {{"description",
             "Frames 'id: <event id>', 'event: <type>', 'data: <the Event as JSON>', and a "
             "keep-alive comment every 15 s; the stream ends when the server stops"},
            {"headers",
             {{"Cache-Control", {{"schema", {{"type", "string"}, {"const", "no-cache"}}}}}}},
            {"content",
             {{"text/event-stream",
               {{"schema", {{"type", "string"}}}, {"x-event-data", oas::ref("Event")}}}}}}},
          {"503", oas::problem("Too many clients stream already: poll /api/events")}}}},
       [context, streams](const httplib::Request& req, httplib::Response& res) {
         std::int64_t after = after_of(req);
         if (req.has_header("Last-Event-ID")) {
           try {
             after = std::stoll(req.get_header_value("Last-Event-ID"));
           } catch (const std::exception&) {
             throw ApiError(400,
                            "Invalid header",
                            "Last-Event-ID must be an event id",
                            {{"Last-Event-ID", "not an integer"}});
           }
         }
         const auto study_id = id_param(req, "study_id");
         const auto run_id = id_param(req, "run_id");
         const int max_streams = context.options.max_event_streams;
         if (++*streams > max_streams) {
           --*streams;
           throw ApiError(503,
                          "Too many event streams",
                          "at most " + std::to_string(max_streams) +
                              " clients may stream events at once; poll /api/events instead");
         }
         std::shared_ptr<Db> d = context.db();
         auto last = std::make_shared<std::int64_t>(after);
         res.set_header("Cache-Control", "no-cache");
         res.set_chunked_content_provider(
             "text/event-stream",
             [&stopping = context.stopping, d, last, study_id, run_id](std::size_t,
                                                                       httplib::DataSink& sink) {
               using namespace std::chrono;
               const auto start = steady_clock::now();
               while (!stopping && steady_clock::now() - start < seconds(15)) {
                 std::vector<Event> events;
                 try {
                   events = events_after(*d, *last, 100, study_id, run_id);
                 } catch (const std::exception& e) {
                   // Past the handler, where an exception would end the process: the stream
                   // ends instead, and the client reconnects with Last-Event-ID.
                   std::fprintf(stderr, "server: event stream ended: %s\n", e.what());
                   return false;
                 }
                 if (!events.empty()) {
                   std::string frames;
                   for (const Event& e : events) frames += sse_frame(e);
                   *last = events.back().id;
                   return sink.write(frames.data(), frames.size());
                 }
                 std::this_thread::sleep_for(milliseconds(250));
               }
               if (stopping) {
                 sink.done();
                 return true;
               }
               static const std::string kKeepAlive = ": keep-alive\n\n";
               return sink.write(kKeepAlive.data(), kKeepAlive.size());
             },
             [streams](bool) { --*streams; });
       }});
}

}  // namespace rollsim::server

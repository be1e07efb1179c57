// What the handlers share about HTTP: reading a body and path parameters, JSON answers, content
// negotiation, and one page of a listing.
#pragma once

#include <httplib.h>

#include <initializer_list>
#include <optional>
#include <regex>
#include <string>

#include "cyclo/service/ids.h"
#include "cyclo/service/problem.h"

namespace cyclo::service {

/// The body as JSON (api::parse_json: 400 invalid_json, too_deep).
json body_of(const httplib::Request& req);
/// The first path parameter as a ULID of `what` ("cam"); 400 invalid_id otherwise.
std::string id_param(const std::smatch& m, const char* what);
/// 400 invalid_parameter for a query parameter not among `known`.
void only_params(const httplib::Request& req, std::initializer_list<const char*> known);
void send_json(httplib::Response& res, int status, const json& body);
/// Whether a Content-Type names JSON: application/json, any case, with at most a UTF-8 charset.
bool is_json_media_type(const std::string& value);
/// The HTTP message carries a body (a Content-Length above 0, or chunks).
bool has_body(const httplib::Request& req);
/// Whether a Prefer header asks for an asynchronous answer (RFC 7240 respond-async).
bool prefers_async(const httplib::Request& req);

/// One page of a listing, newest first: ?limit (1..100, default 20) and ?cursor (the last id of the
/// previous page). `list(n, cursor)` fetches up to n records; `doc` turns one into its document.
template <typename List, typename Doc>
void send_page(const httplib::Request& req, httplib::Response& res, const std::string& path,
                      const std::string& what, List&& list, Doc&& doc) {
  only_params(req, {"limit", "cursor"});
  int limit = 20;
  if (req.has_param("limit")) {
    const std::string v = req.get_param_value("limit");
    const bool digits = !v.empty() && v.size() <= 3 && v.find_first_not_of("0123456789") == std::string::npos;
    limit = digits ? std::stoi(v) : 0;
    if (limit < 1 || limit > 100) throw HttpError(400, "invalid_parameter", "limit must be an integer in [1, 100]");
  }
  std::optional<std::string> cursor;
  if (req.has_param("cursor")) {
    cursor = req.get_param_value("cursor");
    if (!is_ulid(*cursor)) throw HttpError(400, "invalid_parameter", "cursor must be a " + what + " id from next_cursor");
  }
  auto records = list(limit + 1, cursor);
  const bool more = static_cast<int>(records.size()) > limit;
  if (more) records.pop_back();
  json items = json::array();
  for (const auto& r : records) items.push_back(doc(r));
  json out = {{"items", items}, {"next_cursor", nullptr}, {"next", nullptr}};
  if (more) {
    out["next_cursor"] = records.back().id;
    out["next"] = path + "?limit=" + std::to_string(limit) + "&cursor=" + records.back().id;
  }
  send_json(res, 200, out);
}

}  // namespace cyclo::service

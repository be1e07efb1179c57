#include "router.h"

#include "cyclo/service/problem.h"

namespace cyclo::service {

void Router::add(const std::string& method, const std::string& path_template, Access access, Handler h) {
  // "{id}" in a template matches one path segment; the handler validates it.
  const std::string re = std::regex_replace(path_template, std::regex(R"(\{[a-z_]+\})"), "([^/]+)");
  const std::string literal = path_template.find('{') == std::string::npos ? path_template : std::string();
  routes_.push_back({method, literal, std::regex(re), path_template, access, std::move(h), method == "POST" || method == "PATCH"});
}

const Route& Router::match(const httplib::Request& req, std::smatch& m) const {
  std::string allow;
  const std::string method = req.method == "HEAD" ? "GET" : req.method;
  for (const auto& r : routes_) {
    std::smatch mm;
    if (!r.literal.empty() ? r.literal != req.path : !std::regex_match(req.path, mm, r.pattern)) continue;
    if (r.method == method) {
      m = mm;
      return r;
    }
    if (allow.find(r.method) == std::string::npos) allow += (allow.empty() ? "" : ", ") + r.method;
  }
  if (allow.empty()) throw HttpError(404, "not_found", "no resource at " + req.path);
  HttpError e(405, "method_not_allowed", req.method + " is not allowed on " + req.path + " (allowed: " + allow + ")");
  e.allow = allow;
  throw e;
}

}  // namespace cyclo::service

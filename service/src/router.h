// The service's router: routes by method and path template ("/v1/cams/{id}"), each with the access it
// needs and the handler that answers it; a path with no route is 404, a method the path lacks 405 (Allow).
#pragma once

#include <httplib.h>

#include <functional>
#include <regex>
#include <string>
#include <vector>

namespace cyclo::service {

enum class Access { kOpen, kRead, kWrite };

using Handler = std::function<void(const httplib::Request&, httplib::Response&, const std::smatch&)>;

struct Route {
  std::string method;
  std::string literal;  ///< the whole path when the template has no {parameter}
  std::regex pattern;
  std::string name;  ///< metrics label: the path template
  Access access;
  Handler handler;
  bool json_body = false;  ///< takes a JSON body: any body must be application/json (else 415)
};

class Router {
 public:
  /// Adds a route; "{id}" in a template matches one path segment (the handler validates it), and a POST or PATCH
  /// takes a JSON body.
  void add(const std::string& method, const std::string& path_template, Access access, Handler h);
  /// The route for this method and path; throws HttpError 404 / 405.
  const Route& match(const httplib::Request& req, std::smatch& m) const;

 private:
  std::vector<Route> routes_;
};

}  // namespace cyclo::service

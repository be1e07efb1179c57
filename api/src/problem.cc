#include "cyclo/api/problem.h"

#include "cyclo/api/cam.h"
#include "cyclo/hhc/response.h"
#include "cyclo/rotor/kinematics.h"

namespace cyclo::api {

int http_status(Refusal r) {
  switch (r) {
    case Refusal::kBadRequest: return 400;
    case Refusal::kUnauthorized: return 401;
    case Refusal::kForbidden: return 403;
    case Refusal::kNotFound: return 404;
    case Refusal::kMethodNotAllowed: return 405;
    case Refusal::kTimeout: return 408;
    case Refusal::kConflict: return 409;
    case Refusal::kTooLarge: return 413;
    case Refusal::kUriTooLong: return 414;
    case Refusal::kUnsupportedMedia: return 415;
    case Refusal::kUnprocessable: return 422;
    case Refusal::kTooMany: return 429;
    case Refusal::kUnavailable: return 503;
    case Refusal::kStoreFull: return 507;
    case Refusal::kInternal: return 500;
  }
  return 500;
}

Refusal refusal_of_status(int status) {
  for (Refusal r : {Refusal::kBadRequest, Refusal::kUnauthorized, Refusal::kForbidden, Refusal::kNotFound,
                    Refusal::kMethodNotAllowed, Refusal::kTimeout, Refusal::kConflict, Refusal::kTooLarge,
                    Refusal::kUriTooLong, Refusal::kUnsupportedMedia, Refusal::kUnprocessable, Refusal::kTooMany,
                    Refusal::kUnavailable, Refusal::kStoreFull})
    if (http_status(r) == status) return r;
  return status < 500 ? Refusal::kBadRequest : Refusal::kInternal;
}

std::string status_title(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 499: return "Client Closed Request";
    case 503: return "Service Unavailable";
    case 507: return "Insufficient Storage";
    default: return status >= 500 ? "Internal Server Error" : "Error";
  }
}

Problem make_problem(int status, const std::string& code, const std::string& detail, const std::string& pointer) {
  Problem p;
  p.status = status;
  p.body = {{"type", "urn:cyclo:problem:" + code},
            {"title", status_title(status)},
            {"status", status},
            {"detail", detail},
            {"code", code}};
  if (!pointer.empty()) p.body["pointer"] = pointer;
  p.body["errors"] = json::array();
  return p;
}

namespace {

Problem from_field_error(const FieldError& e) {
  const int status = e.code == code::kInvalidJson || e.code == code::kTooDeep ? 400 : 422;
  Problem p = make_problem(status, e.code, e.what(), e.pointer);
  p.body["pointer"] = e.pointer;  // present even when it is the whole document ("")
  p.body["errors"].push_back(error_to_json(e));
  return p;
}

}  // namespace

Problem map_exception(std::exception_ptr ep, const std::string& request_id) {
  try {
    std::rethrow_exception(ep);
  } catch (const OperationError& e) {
    Problem p = make_problem(http_status(e.refusal), e.code, e.what(), e.pointer);
    p.retry_after_s = e.retry_after_s;
    p.allow = e.allow;
    p.challenge = e.challenge;
    return p;
  } catch (const ClientGone& e) {
    return make_problem(499, "client_closed_request", e.what());
  } catch (const hhc::Interrupted& e) {
    if (e.reason == hhc::Interrupted::Reason::kCancelled) return make_problem(499, "client_closed_request", e.what());
    return make_problem(422, "too_much_work", std::string("the computation was stopped: ") + e.what());
  } catch (const TooDeep& e) {
    Problem p = from_field_error(e);
    p.body["limit"] = e.limit;
    return p;
  } catch (const CamCheckFailed& e) {
    Problem p = from_field_error(e);  // 422 infeasible, pointer /cam
    p.body["report"] = e.report;
    return p;
  } catch (const FieldError& e) {
    return from_field_error(e);
  } catch (const rotor::GeometryError& e) {
    return from_field_error(FieldError(code::kInfeasible, "", "a realisable geometry", "", e.what()));
  } catch (const std::invalid_argument& e) {
    return from_field_error(FieldError(code::kInvalidValue, "", "a valid request", "", e.what()));
  } catch (const std::exception& e) {
    Problem p = make_problem(500, "internal", "internal error (request " + request_id + ")");
    p.log_as_error = true;
    p.internal_message = e.what();
    return p;
  } catch (...) {
    Problem p = make_problem(500, "internal", "internal error (request " + request_id + ")");
    p.log_as_error = true;
    p.internal_message = "non-standard exception";
    return p;
  }
}

json problem_error(const Problem& p) {
  if (p.body.contains("errors") && !p.body["errors"].empty()) return p.body["errors"][0];
  json e = {{"code", p.body.value("code", "internal")}, {"message", p.body.value("detail", "")}};
  if (p.body.contains("pointer")) e["pointer"] = p.body["pointer"];
  return e;
}

}  // namespace cyclo::api

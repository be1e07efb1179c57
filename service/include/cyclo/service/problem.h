// Errors to clients are data: every failure becomes an RFC 9457 problem document
// (application/problem+json) with a stable code. map_exception() is the one place where exceptions
// turn into problems; nothing else writes an error response.
//
// Codes (besides the request codes of api::code, which come with 400/422):
//   400 invalid_parameter   a query parameter or path id is malformed
//   401 unauthorized        a token is required and none (or an unknown one) was given
//   403 forbidden           the token lacks the scope the operation needs
//   404 not_found           no such route or resource
//   405 method_not_allowed  the route exists, the method does not (Allow lists those that do)
//   409 job_finished        cancelling a job that has already ended
//   413 payload_too_large   the body exceeds --max-body-bytes
//   429 too_many_jobs       the sweep queue is full (Retry-After)
//   503 overloaded          every compute slot is busy and the wait queue is full (Retry-After)
//   503 shutting_down       the server is stopping
//   500 internal            anything unexpected; the detail names only the request id
#pragma once

#include <exception>
#include <optional>
#include <string>

#include "cyclo/api/reader.h"

namespace cyclo::service {

using api::json;

/// A failure the service raises itself (routing, auth, limits).
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, std::string code, std::string detail, std::string pointer = {})
      : std::runtime_error(detail), status(status), code(std::move(code)), pointer(std::move(pointer)) {}
  int status;
  std::string code;
  std::string pointer;
  std::optional<int> retry_after_s;
  std::string allow;  ///< for 405
};

struct Problem {
  int status = 500;
  json body;                         ///< the problem document
  std::optional<int> retry_after_s;  ///< Retry-After header
  std::string allow;                 ///< Allow header (405)
  bool log_as_error = false;         ///< 500s are logged with the exception's text
  std::string internal_message;      ///< what() of an unexpected exception; never sent
};

/// Standard reason phrase ("Not Found").
std::string status_title(int status);

/// A problem from a status and code (no exception involved).
Problem make_problem(int status, const std::string& code, const std::string& detail, const std::string& pointer = {});

/// The one exception -> problem mapping: HttpError, api::FieldError (400 invalid_json, else 422),
/// rotor::GeometryError (422 infeasible), the cam check failure (422 infeasible with its report),
/// std::invalid_argument (422 invalid_value), anything else 500 internal.
Problem map_exception(std::exception_ptr ep, const std::string& request_id);

}  // namespace cyclo::service

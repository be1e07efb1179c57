// Errors as data, for every front end: the one mapping from an exception to a problem document
// (RFC 9457, application/problem+json) with a stable code. The HTTP service sends the problem with its
// status; the CLI prints the error and exits 2 for a refusal (status below 500), 1 for an internal error.
//
// Operations and the layers under the service (jobs, store) report a refusal as an OperationError with a
// Refusal kind, never an HTTP status: http_status() is the one place a kind becomes a status.
//
// Codes (besides the request codes of api::code, which come with 400/422; too_deep is 400):
//   400 invalid_parameter   a query parameter or path id is malformed
//   400 bad_request         the HTTP message itself is malformed (request line, headers, chunked body)
//   401 unauthorized        a token is required and none (or an unknown one) was given (WWW-Authenticate)
//   403 forbidden           the token lacks the scope the operation needs
//   404 not_found           no such route or resource
//   405 method_not_allowed  the route exists, the method does not (Allow lists those that do)
//   408 request_timeout     the request's head or body did not arrive in time (slow client)
//   409 job_finished        cancelling a job that has already ended
//   409 cam_in_use          deleting a cam a campaign run names
//   409 name_taken          storing a calibration under a name already taken
//   413 payload_too_large   the body exceeds --max-body-bytes
//   415 unsupported_media_type  a body that is not application/json on a JSON operation
//   422 too_much_work       the model work exceeds a synchronous request's budget (deadline, evaluations)
//   429 too_many_jobs       the job queue is full (Retry-After)
//   503 overloaded          every compute slot (or connection worker) is busy (Retry-After)
//   503 too_many_connections  the client address has --max-connections-per-address open (Retry-After)
//   503 shutting_down       the server is stopping
//   507 store_full          the store has reached --store-quota-bytes
//   500 internal            anything unexpected; the detail names only the request id
// 499 (client_closed_request) is no answer: it is what the log records for a request whose client left
// before its work was done.
#pragma once

#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "cyclo/api/reader.h"

namespace cyclo::api {

/// Why an operation refused, whatever carries the answer.
enum class Refusal {
  kBadRequest,        ///< 400
  kUnauthorized,      ///< 401
  kForbidden,         ///< 403
  kNotFound,          ///< 404
  kMethodNotAllowed,  ///< 405
  kTimeout,           ///< 408
  kConflict,          ///< 409
  kTooLarge,          ///< 413
  kUriTooLong,        ///< 414
  kUnsupportedMedia,  ///< 415
  kUnprocessable,     ///< 422
  kTooMany,           ///< 429
  kUnavailable,       ///< 503
  kStoreFull,         ///< 507
  kInternal,          ///< 500
};

/// The HTTP status of a refusal (the one table), and back.
int http_status(Refusal r);
Refusal refusal_of_status(int status);

/// A refusal that is not about a field of the request (a missing resource, a full queue, a busy service).
class OperationError : public std::runtime_error {
 public:
  OperationError(Refusal refusal, std::string code, std::string detail, std::string pointer = {})
      : std::runtime_error(detail), refusal(refusal), code(std::move(code)), pointer(std::move(pointer)) {}
  Refusal refusal;
  std::string code;
  std::string pointer;
  std::optional<int> retry_after_s;
  std::string allow;      ///< for 405
  std::string challenge;  ///< for 401: the WWW-Authenticate value
};

/// The client closed its connection before the answer was ready: the work stops, nothing is answered.
class ClientGone : public std::runtime_error {
 public:
  ClientGone() : std::runtime_error("the client closed the connection") {}
};

struct Problem {
  int status = 500;
  json body;                         ///< the problem document
  std::optional<int> retry_after_s;  ///< Retry-After header
  std::string allow;                 ///< Allow header (405)
  std::string challenge;             ///< WWW-Authenticate header (401)
  bool log_as_error = false;         ///< 500s are logged with the exception's text
  std::string internal_message;      ///< what() of an unexpected exception; never sent
};

/// Standard reason phrase ("Not Found").
std::string status_title(int status);

/// A problem from a status and code (no exception involved).
Problem make_problem(int status, const std::string& code, const std::string& detail, const std::string& pointer = {});

/// The one exception -> problem mapping: OperationError (its refusal's status), FieldError (400 invalid_json
/// and too_deep, with "limit", else 422), rotor::GeometryError (422 infeasible), the cam check failure (422
/// infeasible with its report), std::invalid_argument (422 invalid_value), hhc::Interrupted (422
/// too_much_work; cancelled: as ClientGone), ClientGone (499), anything else 500 internal.
Problem map_exception(std::exception_ptr ep, const std::string& request_id);

/// The error entry of a problem (its "errors"[0] when it has one, else {code, message}) as the CLI prints it.
json problem_error(const Problem& p);

}  // namespace cyclo::api

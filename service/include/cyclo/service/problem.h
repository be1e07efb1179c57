// The service's failures: an HttpError is an api::OperationError raised where the HTTP status is the point
// (routing, auth, content negotiation); everything else raises the transport-free errors of the api layer.
// The exception -> problem mapping, its codes and the problem document are api/problem.h's, shared with the
// CLI; send_problem (server.cc) is the only way an error reaches a client.
#pragma once

#include "cyclo/api/problem.h"

namespace cyclo::service {

using api::json;
using api::ClientGone;
using api::Problem;
using api::make_problem;
using api::map_exception;
using api::status_title;

/// A failure the service raises itself with its HTTP status.
class HttpError : public api::OperationError {
 public:
  HttpError(int status, std::string code, std::string detail, std::string pointer = {})
      : api::OperationError(api::refusal_of_status(status), std::move(code), std::move(detail), std::move(pointer)),
        status(status) {}
  int status;
};

}  // namespace cyclo::service

#pragma once
// Result<T> and Error: how every loader, parser and operation in basso reports failure.
// Error codes are stable (docs/errors.md lists them); one function maps them to HTTP statuses,
// one to CLI exit codes. Exceptions are reserved for programming errors.

#include <expected>
#include <string>
#include <string_view>

namespace basso {

// Stable error codes. Never renumber or reuse: clients and the job store keep them as text.
enum class ErrorCode {
  invalid_argument,  // an option or field has a value outside its range (NaN, <= 0, ...)
  invalid_spec,      // a job spec / config file failed validation (field path in Error::field)
  file_not_found,    // a named input file does not exist
  file_unreadable,   // exists but cannot be read (permissions, is a directory, I/O error)
  bad_format,        // contents are not what the file claims (truncated PNG, text as image)
  too_large,         // input over a configured limit (megapixels, upload bytes, lines)
  parse_error,       // text that does not parse (G-code, JSON), with line and column
  unsupported,       // understood but not supported (G-code word, image depth, dialect)
  impossible_job,    // valid on its own but cannot be done (tool wider than the stock)
  io_error,          // writing an output or talking to a device failed
  timeout,           // a peer did not answer in time
  connection_lost,   // the link to a machine dropped
  controller_error,  // the controller answered error:N
  controller_alarm,  // the controller raised ALARM:N
  protocol_error,    // the peer said something the protocol does not allow
  not_found,         // a named resource (job, machine, tool, artifact) does not exist
  conflict,          // the action is not allowed in the current state
  unsupported_media_type,  // an upload of a content type basso does not take
  cancelled,               // the operation was cancelled by the user
  internal,                // a bug: an invariant broke
};

// The code's stable name, e.g. "invalid_argument".
std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::internal;
  std::string message;  // what is wrong and, where possible, what to do about it
  std::string file;     // the file the problem is in, if any
  int line = 0;         // 1-based line, 0 = not applicable
  int column = 0;       // 1-based column, 0 = not applicable
  std::string field;    // JSON path of the offending field, e.g. "operations[1].stepover_mm"

  // "file:line:column: field: message" with the empty parts left out.
  std::string to_string() const;

  friend bool operator==(const Error&, const Error&) = default;
};

template <class T>
using Result = std::expected<T, Error>;

// Shorthand for returning a failure: `return fail(ErrorCode::bad_format, "not a PNG", path);`
std::unexpected<Error> fail(ErrorCode code, std::string message, std::string file = {},
                            int line = 0, int column = 0);

// HTTP status for an error (422 for invalid input, 404 not found, 409 conflict, ...).
int http_status(ErrorCode code);

// Process exit status for the CLI: 2 = bad input (the user can fix it), 3 = machine or I/O
// failure, 4 = cancelled, 1 = internal failure. 0 is success and never returned here.
int exit_status(ErrorCode code);

}  // namespace basso

#include "basso/base/error.h"

namespace basso {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_argument:
      return "invalid_argument";
    case ErrorCode::invalid_spec:
      return "invalid_spec";
    case ErrorCode::file_not_found:
      return "file_not_found";
    case ErrorCode::file_unreadable:
      return "file_unreadable";
    case ErrorCode::bad_format:
      return "bad_format";
    case ErrorCode::too_large:
      return "too_large";
    case ErrorCode::parse_error:
      return "parse_error";
    case ErrorCode::unsupported:
      return "unsupported";
    case ErrorCode::impossible_job:
      return "impossible_job";
    case ErrorCode::io_error:
      return "io_error";
    case ErrorCode::timeout:
      return "timeout";
    case ErrorCode::connection_lost:
      return "connection_lost";
    case ErrorCode::controller_error:
      return "controller_error";
    case ErrorCode::controller_alarm:
      return "controller_alarm";
    case ErrorCode::protocol_error:
      return "protocol_error";
    case ErrorCode::not_found:
      return "not_found";
    case ErrorCode::conflict:
      return "conflict";
    case ErrorCode::unsupported_media_type:
      return "unsupported_media_type";
    case ErrorCode::cancelled:
      return "cancelled";
    case ErrorCode::internal:
      return "internal";
  }
  return "internal";
}

std::string Error::to_string() const {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    if (line > 0 && column > 0) out += ":" + std::to_string(column);
    out += ": ";
  } else if (line > 0) {
    out += "line " + std::to_string(line);
    if (column > 0) out += ", column " + std::to_string(column);
    out += ": ";
  }
  if (!field.empty()) out += field + ": ";
  out += message;
  return out;
}

std::unexpected<Error> fail(ErrorCode code, std::string message, std::string file, int line,
                            int column) {
  return std::unexpected(Error{code, std::move(message), std::move(file), line, column, {}});
}

int http_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_argument:
    case ErrorCode::invalid_spec:
    case ErrorCode::impossible_job:
      return 422;
    case ErrorCode::bad_format:
    case ErrorCode::parse_error:
      return 400;
    case ErrorCode::file_not_found:
    case ErrorCode::not_found:
      return 404;
    case ErrorCode::conflict:
    case ErrorCode::cancelled:
      return 409;
    case ErrorCode::too_large:
      return 413;
    case ErrorCode::unsupported_media_type:
      return 415;
    case ErrorCode::unsupported:
      return 422;
    case ErrorCode::timeout:
      return 504;
    case ErrorCode::connection_lost:
    case ErrorCode::controller_error:
    case ErrorCode::controller_alarm:
    case ErrorCode::protocol_error:
    case ErrorCode::io_error:
      return 502;
    case ErrorCode::file_unreadable:
    case ErrorCode::internal:
      return 500;
  }
  return 500;
}

int exit_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_argument:
    case ErrorCode::invalid_spec:
    case ErrorCode::file_not_found:
    case ErrorCode::file_unreadable:
    case ErrorCode::bad_format:
    case ErrorCode::too_large:
    case ErrorCode::parse_error:
    case ErrorCode::unsupported:
    case ErrorCode::impossible_job:
    case ErrorCode::not_found:
    case ErrorCode::conflict:
    case ErrorCode::unsupported_media_type:
      return 2;
    case ErrorCode::io_error:
    case ErrorCode::timeout:
    case ErrorCode::connection_lost:
    case ErrorCode::controller_error:
    case ErrorCode::controller_alarm:
    case ErrorCode::protocol_error:
      return 3;
    case ErrorCode::cancelled:
      return 4;
    case ErrorCode::internal:
      return 1;
  }
  return 1;
}

}  // namespace basso

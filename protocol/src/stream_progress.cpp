#include "basso/protocol/stream_progress.h"

namespace basso::protocol {

std::string_view to_string(StreamState state) {
  switch (state) {
    case StreamState::connecting:
      return "connecting";
    case StreamState::preparing:
      return "preparing";
    case StreamState::streaming:
      return "streaming";
    case StreamState::holding:
      return "holding";
    case StreamState::paused_error:
      return "paused_error";
    case StreamState::finishing:
      return "finishing";
    case StreamState::aborting:
      return "aborting";
    case StreamState::done:
      return "done";
    case StreamState::failed:
      return "failed";
    case StreamState::interrupted:
      return "interrupted";
    case StreamState::aborted:
      return "aborted";
  }
  return "unknown";
}

bool is_terminal(StreamState state) {
  return state == StreamState::done || state == StreamState::failed ||
         state == StreamState::interrupted || state == StreamState::aborted;
}

}  // namespace basso::protocol

#include "tracker/core/tracker.h"

namespace rrbench {

std::string TrackStateName(TrackState state) {
  switch (state) {
    case TrackState::kTracking:
      return "tracking";
    case TrackState::kCorrecting:
      return "correcting";
    case TrackState::kLost:
      return "lost";
    case TrackState::kRecovering:
      return "recovering";
  }
  return "unknown";
}

}  // namespace rrbench

#pragma once
/// \file
/// Ground truth and mission events, published by the world.

#include <cstdint>
#include <string>
#include <vector>

namespace vigil::sim {

/// Ground truth at `time` (the time of the agent states the world consumed, i.e. the previous
/// step).
struct WorldState {
  double time = 0.0;
  std::vector<double> slack;  ///< x_i(t) per stationary agent, in scenario order (3.41)
  std::vector<double>
      truth;  ///< mission-defined ground truth (e.g. the intruder's x, y); empty for visitation

  bool operator==(const WorldState&) const = default;
};

enum class EventKind : std::uint8_t {
  kVisit = 0,              ///< agent reached stationary `node`; value = idle gap, slack = r - gap
  kRefuel = 1,             ///< agent reached the base and refuelled; value = fuel taken
  kDeadlineMissed = 2,     ///< node's slack went below 0 at `time`
  kOutOfFuel = 3,          ///< agent ran dry in flight
  kMission = 4,            ///< mission-defined (text says what)
  kParticipantLost = 5,    ///< text = the participant; its samples of the previous step dropped
  kParticipantJoined = 6,  ///< text = the participant; it takes part from this step on
  kVariantChanged = 7,     ///< text = the variant now flown and why ("decentralized: planner lost")
  kPurchase = 8,  ///< agent bought fuel at depot `node` (§3.2); value = fuel, slack = price paid
};
inline constexpr EventKind kLastEventKind = EventKind::kPurchase;

/// The one name of each event kind, for people: the view's event log (`kind`), the Foxglove log
/// line of `vigil record export --mcap` and anything else that prints a kind. "visit", "refuel",
/// "deadline missed", "out of fuel", "mission" (what happened is in the event's text),
/// "participant lost", "participant joined", "variant changed", "purchase"; "event" for a value
/// outside the enum (a newer recording).
constexpr const char* EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kVisit:
      return "visit";
    case EventKind::kRefuel:
      return "refuel";
    case EventKind::kDeadlineMissed:
      return "deadline missed";
    case EventKind::kOutOfFuel:
      return "out of fuel";
    case EventKind::kMission:
      return "mission";
    case EventKind::kParticipantLost:
      return "participant lost";
    case EventKind::kParticipantJoined:
      return "participant joined";
    case EventKind::kVariantChanged:
      return "variant changed";
    case EventKind::kPurchase:
      return "purchase";
  }
  return "event";
}

/// Texts of the pursuit mission's kMission events (the world writes them, the planner and the run
/// metrics read them): value = the intruder's number, node = where (0 = the base).
inline constexpr const char* kIntruderEnter = "intruder enter";
inline constexpr const char* kIntruderPass = "intruder pass";
inline constexpr const char* kIntruderCaptured = "intruder captured";  ///< agent = the capturer
inline constexpr const char* kIntruderLost = "intruder lost";          ///< at the base
/// The marsupial mission's kMission event when the pair's information reaches I_f (5.75):
/// value = J (5.79), slack = I, time = t_f.
inline constexpr const char* kInformationReached = "information reached";

struct MissionEvent {
  EventKind kind = EventKind::kVisit;
  std::uint32_t agent = 0;
  std::int32_t node = -1;
  double time = 0.0;
  double value = 0.0;
  double slack = 0.0;
  std::string text;

  bool operator==(const MissionEvent&) const = default;
};

}  // namespace vigil::sim

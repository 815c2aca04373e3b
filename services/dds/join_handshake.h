#pragma once
/// \file
/// Admitting a joiner over DDS (a restarted, respawned or late process) only once its endpoints
/// and every active member's are matched both ways.
///
/// Fast DDS matches each side of a writer-reader pair separately: a writer sends nothing to a
/// reader it has not matched yet, and a reader drops what it receives from a writer it has not
/// matched yet; a volatile reader never gets either sample back. A joiner that only waits for
/// its own side (or for a fixed time) can miss a live member's first sample to it and be lost.
///
/// The handshake, on vigil/Control and vigil/ControlReply (docs/protocol.md, "Joining a running
/// set"):
/// 1. the world, holding the step boundary that admits joiner X, publishes a "joining" note
///    naming X, X's DDS identity (the GUID prefix of its ready announcement) and the members it
///    must match, and repeats it every kReadyRepeat;
/// 2. each of those members answers "matched" (on vigil/ControlReply, which only the world reads)
///    once its writers matched X's readers and its readers matched X's writers on every topic one
///    writes and the other reads; X answers once its endpoints matched every named member's;
/// 3. the world opens the step whose Clock names X in `joined` when everyone answered and its own
///    endpoints matched X's, or after a bound (it then says who did not answer).
/// Answers are idempotent: a member answers every repeat it can, so a lost answer costs one
/// repeat period.

#include <atomic>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "services/dds/dds_transport.h"
#include "services/dds/endpoints.h"
#include "sim/lockstep.h"
#include "sim/mission_spec.h"
#include "sim/process_plan.h"

namespace vigil::ddsbus {

/// What must match between participants `a` and `b`: (topic, true) for a topic `a` writes and
/// `b` reads (a's writer must have matched b's reader), (topic, false) for one `b` writes and
/// `a` reads. Empty when they exchange nothing.
std::vector<std::pair<sim::Topic, bool>> Between(const Endpoints& a, const Endpoints& b);

/// The "joining" note's detail: the joiner's identity and the members named, "ORIGIN M1,M2".
std::string JoiningDetail(const std::string& origin, const std::vector<std::string>& members);
/// Parses JoiningDetail; false when `detail` is not of that form.
bool ParseJoiningDetail(const std::string& detail, std::string* origin,
                        std::vector<std::string>* members);

/// A member's side: answers the world's "joining" notes of its run once it matched the joiner
/// (or, for the joiner itself, once it matched every member named).
class JoinAnswers {
 public:
  /// `expected`: ExpectedEndpoints of the run's plan.
  JoinAnswers(std::string self, std::string run_id, std::map<std::string, Endpoints> expected);

  /// Reads the notes that arrived since the last call and checks the joiners not yet answered
  /// for the latest note. Call under the transport's lock (it calls nothing of Fast DDS); true
  /// when answers are due (then call Send outside the lock).
  bool Due(const DdsTransport& tr, const Received& rx);
  /// Publishes the due answers on vigil/ControlReply.
  void Send(DdsTransport& tr);

 private:
  bool Matched(const DdsTransport& tr, const Received& rx, const std::string& joiner,
               const std::string& origin, const std::vector<std::string>& members) const;
  const Endpoints* Of(const std::string& name) const;

  std::string self_, run_id_;
  std::map<std::string, Endpoints> endpoints_;  ///< every plan entry's, by name
  struct Pending {
    std::string joiner;
    std::vector<std::string> members;
  };
  std::map<std::string, Pending> open_;  ///< unanswered repeats, by joiner origin
  std::vector<std::string> due_;         ///< joiner origins to answer now
  std::size_t notes_seen_ = 0;
};

/// The world's side, before it opens the step that admits the joiners `sched` has requested:
/// publishes the "joining" notes (repeated) and returns once every joiner and every active member
/// it exchanges samples with answered, and the world's endpoints matched each joiner's
/// (`origin_of`: the DDS identity a member was admitted with). After `timeout` seconds it logs who
/// did not answer and returns; also when `stop` is set. External participants are not waited for.
void AdmitJoiners(DdsTransport& tr, const sim::Lockstep& sched,
                  const std::function<std::string(const std::string&)>& origin_of,
                  const std::string& run_id, double timeout,
                  const std::map<std::string, Endpoints>& expected,
                  const std::vector<std::string>& external, const std::atomic<bool>* stop);

}  // namespace vigil::ddsbus

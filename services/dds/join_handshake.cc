#include "services/dds/join_handshake.h"

#include <algorithm>
#include <chrono>
#include <sstream>

#include <spdlog/spdlog.h>

#include "core/common/field_error.h"
#include "services/dds/step_inbox.h"

namespace vigil::ddsbus {

namespace {

bool Has(const std::vector<sim::Topic>& v, sim::Topic t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

// Our endpoint of `t` on that side exists (a topic we never created cannot be matched).
bool Ours(const DdsTransport& tr, sim::Topic t, bool writer) {
  return (writer ? tr.MatchedReaders(t) : tr.MatchedWriters(t)) >= 0;
}

// Our endpoint of `t` matched one of participant `origin`'s.
bool MatchedOrigin(const Received& rx, sim::Topic t, bool our_writer, const std::string& origin) {
  const auto& per = (our_writer ? rx.matched_readers : rx.matched_writers)[static_cast<int>(t)];
  return per.count(origin) > 0;
}

// Our endpoints (`ours`) and those of the participant with DDS identity `origin` (`theirs`) matched
// both ways, on every topic one writes and the other reads. Under the lock.
bool MatchedBothWays(const DdsTransport& tr, const Received& rx, const Endpoints& ours,
                     const Endpoints& theirs, const std::string& origin) {
  for (const auto& [t, our_writer] : Between(ours, theirs))
    if (Ours(tr, t, our_writer) && !MatchedOrigin(rx, t, our_writer, origin)) return false;
  return true;
}

}  // namespace

std::vector<std::pair<sim::Topic, bool>> Between(const Endpoints& a, const Endpoints& b) {
  std::vector<std::pair<sim::Topic, bool>> v;
  for (int i = 0; i < sim::kTopicCount; ++i) {
    const auto t = static_cast<sim::Topic>(i);
    if (Has(a.pubs, t) && Has(b.subs, t)) v.emplace_back(t, true);
    if (Has(b.pubs, t) && Has(a.subs, t)) v.emplace_back(t, false);
  }
  return v;
}

std::string JoiningDetail(const std::string& origin, const std::vector<std::string>& members) {
  std::string s = origin + " ";
  for (std::size_t i = 0; i < members.size(); ++i) s += (i ? "," : "") + members[i];
  return s;
}

bool ParseJoiningDetail(const std::string& detail, std::string* origin,
                        std::vector<std::string>* members) {
  const auto space = detail.find(' ');
  if (space == std::string::npos || space == 0) return false;
  *origin = detail.substr(0, space);
  members->clear();
  std::stringstream list(detail.substr(space + 1));
  for (std::string m; std::getline(list, m, ',');)
    if (!m.empty()) members->push_back(m);
  return true;
}

JoinAnswers::JoinAnswers(std::string self, std::string run_id,
                         std::map<std::string, Endpoints> expected)
    : self_(std::move(self)), run_id_(std::move(run_id)), endpoints_(std::move(expected)) {}

const Endpoints* JoinAnswers::Of(const std::string& name) const {
  const auto it = endpoints_.find(name);
  return it == endpoints_.end() ? nullptr : &it->second;
}

bool JoinAnswers::Matched(const DdsTransport& tr, const Received& rx, const std::string& joiner,
                          const std::string& origin,
                          const std::vector<std::string>& members) const {
  const Endpoints* mine = Of(self_);
  if (mine == nullptr) return false;
  if (joiner != self_) {
    // A member: matched the joiner's identity exactly (an older process of that name, crashed
    // and not yet expired, may still be matched).
    const Endpoints* theirs = Of(joiner);
    return theirs != nullptr && MatchedBothWays(tr, rx, *mine, *theirs, origin);
  }
  // The joiner: matched every member named (by name: it is the newest process of its own).
  for (const auto& m : members) {
    const Endpoints* theirs = Of(m);
    if (theirs == nullptr || m == self_) continue;
    for (const auto& [t, our_writer] : Between(*mine, *theirs))
      if (Ours(tr, t, our_writer) && !rx.MatchedNames(t, our_writer).count(m)) return false;
  }
  return true;
}

bool JoinAnswers::Due(const DdsTransport& tr, const Received& rx) {
  for (; notes_seen_ < rx.notes.size(); ++notes_seen_) {
    const auto& n = rx.notes[notes_seen_];
    if (n.run_id != run_id_ || n.event != kJoiningEvent) continue;
    std::string origin;
    std::vector<std::string> members;
    if (!ParseJoiningDetail(n.detail, &origin, &members)) continue;
    const bool named =
        n.participant == self_ || std::find(members.begin(), members.end(), self_) != members.end();
    if (named) open_[origin] = Pending{n.participant, std::move(members)};
  }
  for (auto it = open_.begin(); it != open_.end();) {
    if (Matched(tr, rx, it->second.joiner, it->first, it->second.members)) {
      due_.push_back(it->first);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  return !due_.empty();
}

void JoinAnswers::Send(DdsTransport& tr) {
  for (const auto& origin : due_)
    tr.PublishControl(ControlNote{run_id_, self_, kMatchedEvent, origin, "", 0},
                      ControlChannel::kReplies);
  due_.clear();
}

namespace {

std::string Listed(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

void AdmitJoiners(DdsTransport& tr, const sim::Lockstep& sched,
                  const std::function<std::string(const std::string&)>& origin_of,
                  const std::string& run_id, double timeout,
                  const std::map<std::string, Endpoints>& expected,
                  const std::vector<std::string>& external, const std::atomic<bool>* stop) {
  const auto joiners = sched.JoinRequests();
  if (joiners.empty()) return;
  const auto outside = [&](const std::string& n) {
    return std::find(external.begin(), external.end(), n) != external.end();
  };
  struct Wanted {
    std::string origin;
    std::vector<std::string> named;  ///< active members that exchange samples with the joiner
    std::set<std::string> due;       ///< who has not answered yet
  };
  std::map<std::string, Wanted> want;
  for (const auto& x : joiners) {
    Wanted w{origin_of(x), {}, {}};
    for (const auto& m : sched.Active())
      if (m != x && !Between(expected.at(m), expected.at(x)).empty()) w.named.push_back(m);
    for (const auto& m : w.named)
      if (!outside(m)) w.due.insert(m);
    if (!outside(x) && !w.named.empty()) w.due.insert(x);
    want[x] = std::move(w);
  }
  std::size_t seen = 0;
  tr.With([&](Received& rx) { seen = rx.notes.size(); });
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (const auto& [x, w] : want)
      tr.PublishControl(
          ControlNote{run_id, x, kJoiningEvent, JoiningDetail(w.origin, w.named), "", 0});
    bool done = false;
    tr.Wait(
        [&](Received& rx) {
          for (; seen < rx.notes.size(); ++seen) {
            const auto& n = rx.notes[seen];
            if (n.run_id != run_id || n.event != kMatchedEvent) continue;
            for (auto& [x, w] : want)
              if (n.detail == w.origin && origin_of(n.participant) == n.origin)
                w.due.erase(n.participant);
          }
          done = std::all_of(want.begin(), want.end(), [&](const auto& xw) {
            return xw.second.due.empty() &&
                   MatchedBothWays(tr, rx, expected.at("world"), expected.at(xw.first),
                                   xw.second.origin);
          });
          return done;
        },
        kReadyRepeat, stop);
    if (done) {
      for (const auto& [x, w] : want)
        spdlog::info("{} admitted after the join handshake ({} answered, {:.3g} ms)", x,
                     w.named.empty() ? std::string("nobody to match")
                                     : Listed(w.named) + (outside(x) ? "" : " and " + x),
                     SecondsSince(start) * 1e3);
      return;
    }
    if (stop != nullptr && stop->load()) return;
    if (SecondsSince(start) >= timeout) {
      for (const auto& [x, w] : want)
        spdlog::warn(
            "{} joins without the answers of: {} (not matched within {} s)", x,
            w.due.empty() ? std::string("the world") : Listed({w.due.begin(), w.due.end()}),
            PrintNumber(timeout));
      return;
    }
  }
}

}  // namespace vigil::ddsbus

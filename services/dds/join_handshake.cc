#include "services/dds/join_handshake.h"

#include <algorithm>
#include <sstream>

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
    if (theirs == nullptr) return false;
    for (const auto& [t, our_writer] : Between(*mine, *theirs))
      if (Ours(tr, t, our_writer) && !MatchedOrigin(rx, t, our_writer, origin)) return false;
    return true;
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

bool WorldMatched(const DdsTransport& tr, const Received& rx, const Endpoints& world,
                  const Endpoints& joiner, const std::string& origin) {
  for (const auto& [t, our_writer] : Between(world, joiner))
    if (Ours(tr, t, our_writer) && !MatchedOrigin(rx, t, our_writer, origin)) return false;
  return true;
}

}  // namespace vigil::ddsbus

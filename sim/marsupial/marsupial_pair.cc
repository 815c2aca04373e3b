#include "sim/marsupial/marsupial_pair.h"

#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>

namespace vigil::sim {

namespace {

const MarsupialPairConfig& ConfigOf(const MissionSpec& spec) {
  const auto* c = spec.ConfigAs<MarsupialPairConfig>();
  if (c == nullptr)
    throw std::logic_error("the marsupial mission needs a MarsupialPairConfig (Validate first)");
  return *c;
}

Point2 ChainPosition(const marsupial::Chain& c, double t) {
  if (c.nodes.empty()) return Point2::Zero();
  for (std::size_t k = 0; k + 1 < c.nodes.size(); ++k) {
    if (t > c.times[k + 1]) continue;
    const double d = c.times[k + 1] - c.times[k];
    if (!(d > 0)) return c.nodes[k + 1];
    const double f = std::max(0.0, (t - c.times[k]) / d);
    return c.nodes[k] + (c.nodes[k + 1] - c.nodes[k]) * f;
  }
  return c.nodes.back();
}

/// The rate k w / r of an agent at `p` (5.74), or of the signal gamma s / r (5.79).
double Rate(double coefficient, const Point2& p) { return coefficient / p.norm(); }

class PairCoordinator : public Coordinator {
 public:
  std::vector<AgentCommand> Decide(const Knowledge&, const std::vector<std::uint32_t>&) override {
    return {};
  }
};

class PairAgent : public Component {
 public:
  PairAgent(const MissionSpec& spec, std::uint32_t id)
      : config_(ConfigOf(spec)), id_(id), passenger_(id == config_.passenger) {}
  std::vector<Topic> Subscriptions() const override { return {}; }
  std::vector<Topic> Publications() const override { return {Topic::kAgentState}; }
  void Step(const StepContext& ctx, std::span<const Envelope>, Outbox& out) override {
    if (ctx.final) return;
    const Point2 p = PairPosition(SolvedPair(config_).trajectory, passenger_, ctx.time);
    AgentState s;
    s.agent = id_;
    if (ctx.step > 0) s_.distance += (p - Point2(s_.x, s_.y)).norm();
    s.distance = s_.distance;
    s.x = p.x(), s.y = p.y();
    s_ = s;
    out.Publish(s);
  }

 private:
  const MarsupialPairConfig& config_;
  std::uint32_t id_;
  bool passenger_;
  AgentState s_;
};

class PairTruth : public GroundTruth {
 public:
  explicit PairTruth(const MissionSpec& spec) : config_(ConfigOf(spec)), integrator_(config_) {}
  void Step(const StepContext&, std::span<const Envelope> inbox, WorldState&,
            Outbox& out) override {
    bool have_c = false, have_p = false;
    Point2 c = Point2::Zero(), p = Point2::Zero();
    double t = 0.0;
    for (const auto& e : inbox) {
      const auto* s = std::get_if<AgentState>(&e.payload);
      if (s == nullptr) continue;
      t = e.time;
      if (s->agent == config_.carrier) c = Point2(s->x, s->y), have_c = true;
      if (s->agent == config_.passenger) p = Point2(s->x, s->y), have_p = true;
    }
    if (have_c && have_p) {
      if (have_previous_ && !integrator_.done() && integrator_.Add(t_, t, c_, c, p_, p)) {
        out.Publish(MissionEvent{EventKind::kMission, 0, kNoNode, integrator_.final_time(),
                                 integrator_.cost(), integrator_.information(),
                                 kInformationReached});
      }
      c_ = c, p_ = p, t_ = t, have_previous_ = true;
    }
  }

 private:
  const MarsupialPairConfig& config_;
  PairIntegrator integrator_;
  bool have_previous_ = false;
  double t_ = 0.0;
  Point2 c_ = Point2::Zero(), p_ = Point2::Zero();
};

}  // namespace

const marsupial::MarsupialResult& SolvedPair(const MarsupialPairConfig& c) {
  static std::mutex mu;
  static std::map<std::string, marsupial::MarsupialResult> solved;
  std::ostringstream key;
  key.precision(17);
  const auto& p = c.problem;
  key << p.carrier_start.x() << ' ' << p.carrier_start.y() << ' ' << p.carrier.speed << ' '
      << p.carrier.sensor_quality << ' ' << p.carrier.signature << ' ' << p.passenger.speed << ' '
      << p.passenger.sensor_quality << ' ' << p.passenger.signature << ' ' << p.reflectivity << ' '
      << p.sensor_constant << ' ' << p.information << ' ' << c.options.starts << ' '
      << c.options.grid << ' ' << c.options.seed;
  std::lock_guard<std::mutex> lock(mu);
  auto it = solved.find(key.str());
  if (it == solved.end()) it = solved.emplace(key.str(), marsupial::Solve(p, c.options)).first;
  return it->second;
}

Point2 PairPosition(const marsupial::Trajectory& t, bool passenger, double time) {
  if (passenger && time >= t.alpha && t.beta > t.alpha) return ChainPosition(t.passenger, time);
  return ChainPosition(t.carrier, time);
}

PairIntegrator::PairIntegrator(const MarsupialPairConfig& c)
    : c_(c), alpha_(SolvedPair(c).trajectory.alpha) {}

bool PairIntegrator::Add(double t0, double t1, const Point2& carrier0, const Point2& carrier1,
                         const Point2& passenger0, const Point2& passenger1) {
  if (done_ || !(t1 > t0)) return false;
  const auto& p = c_.problem;
  const double kc = p.reflectivity * p.carrier.sensor_quality;
  const double kp = p.reflectivity * p.passenger.sensor_quality;
  const double gc = p.sensor_constant * p.carrier.signature;
  const double gp = p.sensor_constant * p.passenger.signature;
  const double dt = t1 - t0;
  double di = 0.5 * dt * (Rate(kc, carrier0) + Rate(kc, carrier1));
  double dj = 0.5 * dt * (Rate(gc, carrier0) + Rate(gc, carrier1));
  if (t1 >
      alpha_) {  // the passenger is deployed from alpha on (before, it rides: no sense, no signal)
    const double from = std::max(t0, alpha_);
    const Point2 start = passenger0 + (passenger1 - passenger0) * ((from - t0) / dt);
    di += 0.5 * (t1 - from) * (Rate(kp, start) + Rate(kp, passenger1));
    dj += 0.5 * (t1 - from) * (Rate(gp, start) + Rate(gp, passenger1));
  }
  if (information_ + di < p.information) {
    information_ += di, cost_ += dj;
    return false;
  }
  const double f = (p.information - information_) / di;  // the crossing, linearly within the step
  information_ = p.information;
  cost_ += f * dj;
  final_time_ = t0 + f * dt;
  done_ = true;
  return true;
}

std::unique_ptr<Coordinator> MarsupialMission::MakeCoordinator(const MissionSpec&) const {
  return std::make_unique<PairCoordinator>();
}

std::unique_ptr<GroundTruth> MarsupialMission::MakeGroundTruth(const MissionSpec& spec) const {
  return std::make_unique<PairTruth>(spec);
}

std::unique_ptr<Component> MarsupialMission::MakeAgent(const MissionSpec& spec,
                                                       std::uint32_t id) const {
  return std::make_unique<PairAgent>(spec, id);
}

Validation ValidatePair(const MissionSpec& spec) {
  const auto* c = spec.ConfigAs<MarsupialPairConfig>();
  if (c == nullptr)
    return FieldError{"marsupial_pair", "a marsupial_pair section (the pair's parameters)", "none"};
  if (spec.Mobile(c->carrier) == nullptr || spec.Mobile(c->passenger) == nullptr ||
      c->carrier == c->passenger)
    return FieldError{"marsupial_pair.carrier",
                      "the ids of two mobile agents: the carrier and the passenger",
                      std::to_string(c->carrier) + ", " + std::to_string(c->passenger)};
  if (!c->start_given) {
    for (const std::uint32_t id : {c->carrier, c->passenger})
      if (spec.Mobile(id)->start_node != kBaseNode)
        return FieldError{"mobile", "the pair starting at the base (the carrier's start, 5.68)",
                          "agent " + std::to_string(id) + " elsewhere"};
    if (!spec.has_base)
      return FieldError{"depots", "a base, or marsupial_pair.carrier_start (5.68)", "none"};
  }
  if (auto e = c->problem.Validate()) return e;
  if (auto e = c->options.Validate()) return e;
  const auto& r = SolvedPair(*c);
  if (!r.HasAnswer())
    return FieldError{"marsupial_pair", "a problem core/marsupial solves", r.message};
  return std::nullopt;
}

Validation MarsupialMission::Validate(const MissionSpec& spec) const {
  if (spec.mobile.size() != 2)
    return FieldError{"mobile", "two mobile agents: the carrier and the passenger",
                      std::to_string(spec.mobile.size())};
  if (spec.stationary.size() != 1 || spec.stationary[0].position.norm() != 0.0)
    return FieldError{"stationary",
                      "one stationary agent at the origin (the object and the opponent's sensor)",
                      std::to_string(spec.stationary.size()) + " entries"};
  return ValidatePair(spec);
}

}  // namespace vigil::sim

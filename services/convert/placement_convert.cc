#include "services/convert/placement_convert.h"

#include <cmath>
#include <map>

#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {
namespace {

using placement::Location;

[[noreturn]] void Fail(const std::string& source, const std::string& field,
                       const std::string& expected, const std::string& got = "") {
  throw io::InputError(source, FieldError{field, expected, got});
}

std::string DefaultAgentName(std::size_t j) {
  std::string s;
  for (std::size_t k = j + 1; k > 0; k = (k - 1) / 26)
    s.insert(s.begin(), static_cast<char>('A' + (k - 1) % 26));
  return s;
}

}  // namespace

pb::PlacementGraph LoadPlacementGraph(const std::string& path) {
  pb::PlacementGraph g;
  io::LoadJsonMessage(path, &g);
  return g;
}

PlacementInput ToPlacementInput(const pb::PlacementGraph& graph, const std::string& source,
                                const std::vector<double>& variances,
                                placement::Estimator estimator, placement::Objective objective) {
  PlacementInput in;
  in.name = graph.name();
  auto& p = in.problem;
  auto& mg = p.graph;
  std::map<std::uint32_t, int> index;
  int with_position = 0;
  for (int i = 0; i < graph.nodes_size(); ++i) {
    const auto& node = graph.nodes(i);
    const std::string field = FieldPath("nodes", static_cast<std::size_t>(i), "id");
    if (node.id() == 0) Fail(source, field, "an id >= 1", "0");
    if (!index.emplace(node.id(), i).second) {
      Fail(source, field, "an id no other node has", std::to_string(node.id()));
    }
    in.node_ids.push_back(node.id());
    in.node_names.push_back(node.name().empty() ? "node " + std::to_string(node.id())
                                                : node.name());
    if (node.has_position()) {
      ++with_position;
      if (!std::isfinite(node.position().x()) || !std::isfinite(node.position().y())) {
        Fail(source, FieldPath("nodes", static_cast<std::size_t>(i), "position"),
             "finite coordinates");
      }
    }
  }
  mg.num_nodes = graph.nodes_size();
  if (with_position != 0 && with_position != graph.nodes_size()) {
    Fail(source, "nodes", "a position on every node or on none",
         std::to_string(with_position) + " of " + std::to_string(graph.nodes_size()));
  }
  if (with_position) {
    for (const auto& node : graph.nodes())
      mg.positions.emplace_back(node.position().x(), node.position().y());
  }
  std::vector<double> row(static_cast<std::size_t>(mg.num_nodes), 0.0);
  for (int k = 0; k < graph.edges_size(); ++k) {
    const auto& e = graph.edges(k);
    const auto ks = static_cast<std::size_t>(k);
    const auto from = index.find(e.from()), to = index.find(e.to());
    if (from == index.end())
      Fail(source, FieldPath("edges", ks, "from"), "the id of a node in `nodes`",
           std::to_string(e.from()));
    if (to == index.end())
      Fail(source, FieldPath("edges", ks, "to"), "the id of a node in `nodes`",
           std::to_string(e.to()));
    if (!std::isfinite(e.probability()) || e.probability() <= 0.0) {
      Fail(source, FieldPath("edges", ks, "probability"),
           graph.normalize() ? "a weight > 0" : "a probability in (0, 1]",
           PrintNumber(e.probability()));
    }
    double length = e.length();
    if (!std::isfinite(length) || length < 0.0) {
      Fail(source, FieldPath("edges", ks, "length"), "a length > 0 (0 = Euclidean distance)",
           PrintNumber(length));
    }
    if (length == 0.0) {
      if (!with_position) {
        Fail(source, FieldPath("edges", ks, "length"),
             "a length > 0 (0 means the Euclidean distance, which needs node positions)", "0");
      }
      length = (mg.positions[static_cast<std::size_t>(from->second)] -
                mg.positions[static_cast<std::size_t>(to->second)])
                   .norm();
    }
    mg.edges.push_back({from->second, to->second, e.probability(), length});
    row[static_cast<std::size_t>(from->second)] += e.probability();
  }
  if (graph.normalize()) {
    for (auto& e : mg.edges) e.probability /= row[static_cast<std::size_t>(e.from)];
  }
  if (graph.object_speed() < 0.0 || !std::isfinite(graph.object_speed())) {
    Fail(source, "object_speed", "a speed > 0 (0 = unit velocity)",
         PrintNumber(graph.object_speed()));
  }
  mg.speed = graph.object_speed() > 0.0 ? graph.object_speed() : 1.0;

  p.variances = variances.empty() ? std::vector<double>(graph.agent_variances().begin(),
                                                        graph.agent_variances().end())
                                  : variances;
  if (p.variances.empty()) {
    Fail(source, "agent_variances", "the sensor variances of the agents (or --agents)");
  }
  const auto g = p.variances.size();
  if (graph.agent_names_size() != 0 && static_cast<std::size_t>(graph.agent_names_size()) == g) {
    in.agent_names.assign(graph.agent_names().begin(), graph.agent_names().end());
  } else if (graph.agent_names_size() != 0 && variances.empty()) {
    Fail(source, "agent_names", "one name per agent (" + std::to_string(g) + ")",
         std::to_string(graph.agent_names_size()));
  } else {
    for (std::size_t j = 0; j < g; ++j) in.agent_names.push_back(DefaultAgentName(j));
  }
  if (graph.covariance_size() != 0) {
    if (static_cast<std::size_t>(graph.covariance_size()) != g * g) {
      Fail(source, "covariance", "g x g = " + std::to_string(g * g) + " numbers (row-major)",
           std::to_string(graph.covariance_size()));
    }
    const auto gi = static_cast<Eigen::Index>(g);
    p.covariance.resize(gi, gi);
    for (Eigen::Index a = 0; a < gi; ++a)
      for (Eigen::Index b = 0; b < gi; ++b)
        p.covariance(a, b) = graph.covariance(static_cast<int>(a * gi + b));
  }
  p.object_mean = graph.object().mean();
  p.object_variance = graph.object().variance();
  p.estimator = estimator;
  p.objective = objective;
  p.allow_colocation = !graph.forbid_colocation();
  if (auto e = p.Validate()) throw io::InputError(source, *e);
  if (mg.positions.empty()) mg.positions = placement::LayoutFromLengths(mg);
  return in;
}

std::string LocationLabel(const PlacementInput& in, const Location& l) {
  const auto id = [&](int i) { return std::to_string(in.node_ids[static_cast<std::size_t>(i)]); };
  return l.IsNode() ? "node " + id(l.from) : "edge " + id(l.from) + "->" + id(l.to);
}

pb::Scenario ToScenario(const PlacementInput& in, const std::vector<int>& assignment,
                        const std::vector<double>& recurrence_times) {
  const auto& mg = in.problem.graph;
  const auto locations = mg.Locations();
  const int n = mg.num_nodes;
  std::map<int, std::string> holders;            // location -> "A+B"
  std::map<int, std::vector<double>> variances;  // location -> its agents' sensor variances
  for (std::size_t j = 0; j < assignment.size(); ++j) {
    auto& h = holders[assignment[j]];
    h += (h.empty() ? "" : "+") + in.agent_names[j];
    variances[assignment[j]].push_back(in.problem.variances[j]);
  }
  const Eigen::VectorXd pi = placement::StationaryDistribution(mg.TransitionMatrix());
  const std::vector<double> priors = placement::LocationPriors(mg, pi);
  pb::Scenario s;
  // The sensing mission's section (docs/sensing.md): one site per covered location.
  auto* sensing = s.mutable_sensing();
  sensing->set_estimator(in.problem.estimator == placement::Estimator::kMap ? "map" : "mle");
  sensing->set_object_mean(in.problem.object_mean);
  sensing->set_object_variance(in.problem.object_variance);
  sensing->set_object_speed(mg.speed);
  auto add_site = [&](std::uint32_t id, int l) {
    auto* site = sensing->add_sites();
    site->set_stationary(id);
    for (const double v : variances[l]) site->add_variances(v);
    site->set_prior(priors[static_cast<std::size_t>(l)]);
  };
  s.set_name(in.name.empty() ? "placement" : in.name + " (placement)");
  s.set_description(
      "written by vigil place: stationary agents at the covered locations with "
      "revisit deadlines r = b (4.56); junctions are graph nodes without a sensor");
  std::uint32_t next_id = 0;
  for (auto id : in.node_ids) next_id = std::max(next_id, id);
  for (int i = 0; i < n; ++i) {
    auto* st = s.add_stationary();
    st->set_id(in.node_ids[static_cast<std::size_t>(i)]);
    const auto& pos = mg.positions[static_cast<std::size_t>(i)];
    st->mutable_position()->set_x(pos.x());
    st->mutable_position()->set_y(pos.y());
    const auto h = holders.find(i);
    if (h != holders.end()) {
      st->set_name(in.node_names[static_cast<std::size_t>(i)] + ": " + h->second);
      st->set_deadline(recurrence_times[static_cast<std::size_t>(i)]);
      add_site(st->id(), i);
    } else {
      st->set_name(in.node_names[static_cast<std::size_t>(i)]);
      st->set_junction(true);
    }
  }
  for (std::size_t k = 0; k < mg.edges.size(); ++k) {
    const auto& e = mg.edges[k];
    const int l = n + static_cast<int>(k);
    const std::uint32_t a = in.node_ids[static_cast<std::size_t>(e.from)];
    const std::uint32_t b = in.node_ids[static_cast<std::size_t>(e.to)];
    const auto h = holders.find(l);
    // The chain (4.1) as the pursuit intruder's model: p_ij on the edge's road (on its first
    // half when a sensor splits it; the second half is taken for sure).
    auto transition = [&](std::uint32_t from, std::uint32_t to, double p) {
      for (auto* list :
           {s.mutable_pursuit()->mutable_transitions(), sensing->mutable_transitions()}) {
        auto* t = list->Add();
        t->set_from(from), t->set_to(to), t->set_probability(p);
      }
    };
    if (h == holders.end()) {
      auto* road = s.add_roads();
      road->set_from(a);
      road->set_to(b);
      road->set_length(e.length);
      road->set_one_way(true);
      transition(a, b, e.probability);
      continue;
    }
    auto* st = s.add_stationary();
    st->set_id(++next_id);
    st->set_name(LocationLabel(in, locations[static_cast<std::size_t>(l)]) +
                 " midpoint: " + h->second);
    const Point2 mid = 0.5 * (mg.positions[static_cast<std::size_t>(e.from)] +
                              mg.positions[static_cast<std::size_t>(e.to)]);
    st->mutable_position()->set_x(mid.x());
    st->mutable_position()->set_y(mid.y());
    st->set_deadline(recurrence_times[static_cast<std::size_t>(l)]);
    add_site(next_id, l);
    for (auto [u, v] : {std::pair{a, next_id}, std::pair{next_id, b}}) {
      auto* road = s.add_roads();
      road->set_from(u);
      road->set_to(v);
      road->set_length(e.length / 2.0);
      road->set_one_way(true);
    }
    transition(a, next_id, e.probability);
    transition(next_id, b, 1.0);
  }
  // Where the intruder enters, and where the sensed object starts: the chain's stationary
  // distribution over the graph's nodes.
  for (int i = 0; i < n; ++i) {
    for (auto* list : {s.mutable_pursuit()->mutable_initial(), sensing->mutable_initial()}) {
      auto* entry = list->Add();
      entry->set_node(in.node_ids[static_cast<std::size_t>(i)]);
      entry->set_probability(pi(i));
    }
  }
  return s;
}

pb::Scenario MergeIntoTemplate(const pb::Scenario& placed, const pb::Scenario& tmpl) {
  pb::Scenario out = tmpl;
  out.set_name(placed.name());
  out.set_description(placed.description() + " (mission from a template: " + tmpl.name() + ")");
  *out.mutable_stationary() = placed.stationary();
  *out.mutable_roads() = placed.roads();
  // Sensing (Chapter 4): the placement's sites and chain, whatever the template said.
  if (tmpl.has_sensing() || tmpl.runtime().mission() == "sensing" ||
      tmpl.runtime().mission() == "mixed")
    *out.mutable_sensing() = placed.sensing();
  else
    out.clear_sensing();
  if (!tmpl.has_pursuit()) return out;
  // Pursuit (§3.3): the placement's chain is the intruder's model (its entries and transitions
  // replace the template's, which name the template's nodes), and the base joins the network by
  // a two-way road to its nearest node. The chain never leads there, so intruders roam the
  // network until they are captured or the mission ends.
  *out.mutable_pursuit()->mutable_initial() = placed.pursuit().initial();
  *out.mutable_pursuit()->mutable_transitions() = placed.pursuit().transitions();
  for (const auto& d : tmpl.depots()) {
    if (!d.is_base()) continue;
    const Point2 base(d.position().x(), d.position().y());
    const pb::StationaryAgent* nearest = nullptr;
    double best = 0.0;
    for (const auto& st : placed.stationary()) {
      const double dist = (Point2(st.position().x(), st.position().y()) - base).norm();
      if (nearest == nullptr || dist < best) nearest = &st, best = dist;
    }
    if (nearest == nullptr) break;
    auto* road = out.add_roads();
    road->set_from(nearest->id());
    road->set_to(0);
    auto* none = out.mutable_pursuit()->add_transitions();
    none->set_from(nearest->id()), none->set_to(0), none->set_probability(0.0);
    break;
  }
  return out;
}

}  // namespace vigil::convert

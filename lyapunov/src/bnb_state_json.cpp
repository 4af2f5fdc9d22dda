// SPDX-License-Identifier: GPL-3.0-or-later
// A branch and bound's state as JSON (asmc/lyapunov/bnb_state_json.hpp).
#include "asmc/lyapunov/bnb_state_json.hpp"

#include "asmc/exec/executor.hpp"

using asmc::exec::exact_number;
using nlohmann::json;

namespace asmc::lyapunov {
namespace {

json box_json(const IntervalVector& b) {
  json j = json::array();
  for (Eigen::Index i = 0; i < b.size(); ++i)
    j.push_back(json::array({exact_number(b(i).lower()), exact_number(b(i).upper())}));
  return j;
}
IntervalVector box_from(const json& j) {
  IntervalVector b(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    b(static_cast<Eigen::Index>(i)) = Interval(exact_number(j[i][0]), exact_number(j[i][1]));
  return b;
}
json vector_json(const Eigen::VectorXd& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(exact_number(v(i)));
  return j;
}
Eigen::VectorXd vector_from(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = exact_number(j[i]);
  return v;
}

}  // namespace

json bnb_state_json(const BnbState& s) {
  const BnbResult& r = s.result;
  json queue = json::array(), leaves = json::array();
  for (const auto& n : s.queue)
    queue.push_back({box_json(n.box), n.depth, n.id, exact_number(n.key)});
  for (const auto& l : r.leaves)
    leaves.push_back({box_json(l.box), static_cast<int>(l.verdict), l.depth});
  json cx = nullptr;
  if (r.counterexample)
    cx = {vector_json(r.counterexample->point), exact_number(r.counterexample->margin_double),
          r.counterexample->rechecked};
  return {{"queue", queue},
          {"next_id", s.next_id},
          {"fractions",
           {exact_number(r.certified_fraction), exact_number(r.refuted_fraction),
            exact_number(r.undecided_fraction)}},
          {"boxes", r.boxes},
          {"max_depth", r.max_depth},
          {"seconds", exact_number(r.seconds)},
          {"mean_value_helped", r.mean_value_helped},
          {"counterexample", cx},
          {"leaves", leaves}};
}

BnbState bnb_state_from_json(const json& j) {
  BnbState s;
  for (const auto& n : j.at("queue"))
    s.queue.push_back({box_from(n[0]), n[1].get<int>(), n[2].get<long>(), exact_number(n[3])});
  s.next_id = j.at("next_id").get<long>();
  BnbResult& r = s.result;
  r.certified_fraction = exact_number(j.at("fractions")[0]);
  r.refuted_fraction = exact_number(j.at("fractions")[1]);
  r.undecided_fraction = exact_number(j.at("fractions")[2]);
  r.boxes = j.at("boxes").get<long>();
  r.max_depth = j.at("max_depth").get<int>();
  r.seconds = exact_number(j.at("seconds"));
  r.mean_value_helped = j.at("mean_value_helped").get<long>();
  if (const json& c = j.at("counterexample"); !c.is_null())
    r.counterexample = Counterexample{vector_from(c[0]), exact_number(c[1]), c[2].get<bool>()};
  for (const auto& l : j.at("leaves"))
    r.leaves.push_back({box_from(l[0]), static_cast<BoxVerdict>(l[1].get<int>()), l[2].get<int>()});
  return s;
}

}  // namespace asmc::lyapunov

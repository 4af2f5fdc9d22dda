// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/verify_search.hpp"

#include <memory>

#include "asmc/app/distributed.hpp"
#include "asmc/app/progress.hpp"

namespace ly = asmc::lyapunov;
using nlohmann::json;

namespace asmc::app {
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

json bnb_state_json(const ly::BnbState& s) {
  const ly::BnbResult& r = s.result;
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

ly::BnbState bnb_state_from_json(const json& j) {
  ly::BnbState s;
  for (const auto& n : j.at("queue"))
    s.queue.push_back({box_from(n[0]), n[1].get<int>(), n[2].get<long>(), exact_number(n[3])});
  s.next_id = j.at("next_id").get<long>();
  ly::BnbResult& r = s.result;
  r.certified_fraction = exact_number(j.at("fractions")[0]);
  r.refuted_fraction = exact_number(j.at("fractions")[1]);
  r.undecided_fraction = exact_number(j.at("fractions")[2]);
  r.boxes = j.at("boxes").get<long>();
  r.max_depth = j.at("max_depth").get<int>();
  r.seconds = exact_number(j.at("seconds"));
  r.mean_value_helped = j.at("mean_value_helped").get<long>();
  if (const json& c = j.at("counterexample"); !c.is_null())
    r.counterexample = ly::Counterexample{vector_from(c[0]), exact_number(c[1]), c[2].get<bool>()};
  for (const auto& l : j.at("leaves"))
    r.leaves.push_back(
        {box_from(l[0]), static_cast<ly::BoxVerdict>(l[1].get<int>()), l[2].get<int>()});
  return s;
}

ly::BnbRun search(const ly::Property& property, const ly::BnbSettings& settings, bool interruptible,
                  const std::optional<json>& resume, bool local) {
  const Ranks ranks = local ? Ranks{} : mpi_ranks();
  ly::BnbDistribution d;
  d.rank = ranks.rank;
  d.size = ranks.size;
  if (!local) {
    auto shares = std::make_shared<RankShares>();
    d.share = [shares](std::size_t count) { return shares->share(count); };
    d.all_gather = [shares](std::size_t count, const std::vector<std::vector<double>>& mine) {
      return shares->all_gather(count, mine);
    };
  }
  if (interruptible)
    d.stop = [] {
      test_interrupt_tick();  // a tick per batch on every rank: the same batch everywhere
      return interrupt_requested_anywhere();
    };
  Progress progress("asmc verify: boxes", static_cast<std::size_t>(settings.max_boxes),
                    ranks.root());
  if (progress.shown())
    d.progress = [&progress](long boxes, long) {
      progress.update(static_cast<std::size_t>(boxes));
    };
  std::optional<ly::BnbState> from;
  if (resume) from = bnb_state_from_json(*resume);
  return ly::verify(property, settings, d, from ? &*from : nullptr);
}

}  // namespace asmc::app

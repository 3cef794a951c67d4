#include "replica_tables.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "shaker/statistics.hpp"

namespace shaker {

namespace {

constexpr const char* kSeedKey = "schedule.seed";

// One state's replicas: the sweep's rows with the same swept values but the seed.
struct State {
  std::string name;  // "run10" (its points' label less the seed), "eps=0.9, rho=0.4", or "all"
  std::vector<const SweepRow*> rows;
};

std::vector<State> states(const std::vector<SweepRow>& rows) {
  std::vector<State> out;
  std::map<std::string, std::size_t> index;
  for (const auto& row : rows) {
    const auto seed = std::find_if(row.varied.begin(), row.varied.end(), [](const auto& kv) { return kv.first == kSeedKey; });
    if (seed == row.varied.end()) continue;
    std::string values;  // what the state's points share
    for (const auto& [key, value] : row.varied)
      if (key != kSeedKey) values += fmt::format("{}{}={}", values.empty() ? "" : ", ", key.substr(key.rfind('.') + 1), value);
    const auto [it, fresh] = index.emplace(values, out.size());
    if (fresh) {
      // Named as its points are, less their seed ("run10" for "run10,seed=3"), else by its values.
      const std::string suffix = ",seed=" + seed->second;
      const bool labelled = row.label.size() > suffix.size() && row.label.ends_with(suffix);
      out.push_back({labelled ? row.label.substr(0, row.label.size() - suffix.size()) : values.empty() ? "all" : values, {}});
    }
    out[it->second].rows.push_back(&row);
  }
  std::erase_if(out, [](const State& s) { return s.rows.size() < 2; });
  return out;
}

std::vector<const char*> quantities(const State& s) {
  std::vector<const char*> q = {"E", "T", "E_xx", "E_yy", "E_zz", "Gamma", "E_com_xx"};
  if (std::any_of(s.rows.begin(), s.rows.end(), [](const SweepRow* r) { return r->result.scene.rough(); }))
    q.insert(q.end(), {"E_rot", "Gamma_rot", "rot_over_trans"});
  return q;
}

struct Line {
  const char* quantity;
  std::size_t refused;  // seeds with no mean (not steady)
  ReplicaEstimate estimate;
};

std::vector<Line> lines(const State& s) {
  std::vector<Line> out;
  for (const char* q : quantities(s)) {
    std::vector<double> means, errors;
    for (const SweepRow* row : s.rows) {
      const auto it = row->result.means.find(q);
      if (!row->result.steady || it == row->result.means.end()) continue;
      means.push_back(it->second.mean);
      errors.push_back(it->second.error);
    }
    if (means.size() >= 2) out.push_back({q, s.rows.size() - means.size(), replica_estimate(means, errors)});
  }
  return out;
}

}  // namespace

std::string replicas_csv(const std::vector<SweepRow>& rows) {
  const auto all = states(rows);
  if (all.empty()) return "";
  std::string out = "state,quantity,replicas,not_steady,mean,error,scatter,mean_quoted_error,ratio,ratio_low,ratio_high\n";
  for (const auto& s : all)
    for (const auto& l : lines(s)) {
      const ReplicaEstimate& r = l.estimate;
      out += fmt::format("{},{},{},{},{:.10g},{:.3g},{:.3g},{:.3g},{:.3g},{:.3g},{:.3g}\n", csv_field(s.name), l.quantity, r.replicas,
                         l.refused, r.mean, r.error, r.scatter, r.quoted, r.ratio, r.ratio_low, r.ratio_high);
    }
  return out;
}

std::string replicas_markdown(const std::vector<SweepRow>& rows) {
  const auto all = states(rows);
  if (all.empty()) return "";
  std::string out =
      "\n## Replicas: the seeds of each state\n\n"
      "Points that differ only in schedule.seed are independent runs of one state. Mean: over their means;\n"
      "error: their scatter / sqrt(replicas), which no correlation too slow for one run can hide; ratio: that\n"
      "scatter over the mean error the runs quote, with its 95% interval. Where the interval lies above 1 the\n"
      "runs' own errors are too small at this state: quote the replicas' error (docs/model.md).\n\n"
      "| state | replicas | not steady | quantity | mean | error | scatter | mean quoted error | ratio (95% interval) |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : all) {
    bool first = true;
    for (const auto& l : lines(s)) {
      const ReplicaEstimate& r = l.estimate;
      const std::string ratio = r.quoted > 0 ? fmt::format("{:.2f} ({:.2f}-{:.2f})", r.ratio, r.ratio_low, r.ratio_high) : "—";
      Estimate pooled;
      pooled.mean = r.mean;
      pooled.error = r.error;
      pooled.resolved = true;
      out += fmt::format("| {} | {} | {} | {} | {} | {:.3g} | {:.3g} | {:.3g} | {} |\n", first ? s.name : "",
                         first ? fmt::format("{}", s.rows.size()) : "", first ? fmt::format("{}", l.refused) : "", l.quantity,
                         format_estimate(pooled), r.error, r.scatter, r.quoted, ratio);
      first = false;
    }
  }
  return out;
}

}  // namespace shaker

#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include <fmt/format.h>

#include "io/outputs.hpp"
#include "io/species_outputs.hpp"
#include "shaker/theory.hpp"

namespace shaker {

std::string format_estimate(const Estimate& e) {
  if (!std::isfinite(e.mean)) return "n/a";
  if (!(e.error > 0)) return fmt::format("{:.6g}", e.mean);
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(e.error))));
  return fmt::format("{:.{}f} ± {:.{}f}{}", e.mean, decimals, e.error, decimals, e.flagged() ? "*" : "");
}

const std::string kUnresolvedNote =
    "* error not resolved (no blocking plateau, a correlation time long against the run, or the blocking and "
    "autocorrelation errors disagreeing): the error is a lower bound at best; average longer";

namespace {
std::string mean_or_dash(const RunResult& r, const std::string& key) {
  if (!r.steady) return "—";
  auto it = r.means.find(key);
  return it == r.means.end() ? "—" : format_estimate(it->second);
}
bool unresolved(const RunResult& r, std::initializer_list<const char*> keys) {
  if (!r.steady) return false;
  for (const char* k : keys) {
    auto it = r.means.find(k);
    if (it != r.means.end() && it->second.flagged()) return true;
  }
  return false;
}
// A mixture's means per species, its temperature ratios and segregation, and the two-species
// theory beside them.
std::string species_block(const RunResult& r) {
  const Scene& s = r.scene;
  const Mixture m = s.species_mixture();
  std::string out = "  per species (T_s = (2/3) E_com,s, about the mixture's centre of mass):\n";
  out += fmt::format("  {:<11}", "");
  for (const Species& sp : m.species) out += fmt::format(" {:<22}", sp.name);
  out += "\n";
  out += fmt::format("  {:<11}", "N, sigma, m");
  for (std::size_t k = 0; k < m.count(); ++k)
    out += fmt::format(" {:<22}", fmt::format("{}, {:g}, {:.4g}", s.species[k].n, m.species[k].sigma, m.species[k].mass));
  out += "\n";
  const char* rows[][2] = {{"E*", "E"}, {"T*", "T"}, {"E_xx*", "E_xx"}, {"E_yy*", "E_yy"}, {"E_zz*", "E_zz"},
                           {"E_com,xx*", "E_com_xx"}, {"Gamma", "Gamma"}, {"E_rot*", "E_rot"}};
  for (const auto& row : rows) {
    if (std::string(row[1]) == "E_rot" && !s.rough()) continue;
    out += fmt::format("  {:<11}", row[0]);
    for (const Species& sp : m.species) out += fmt::format(" {:<22}", mean_or_dash(r, fmt::format("{}_{}", row[1], sp.name)));
    out += "\n";
  }
  for (std::size_t k = 1; k < m.count(); ++k) {
    const std::string key = fmt::format("T_{}_over_T_{}", m.species[0].name, m.species[k].name);
    out += fmt::format("  {:<11} {} (the mean of each cycle's ratio)\n", fmt::format("T_{}/T_{}", m.species[0].name, m.species[k].name),
                       mean_or_dash(r, key));
  }
  if (r.segregation)
    out += fmt::format("  segregation d_B - d_A = {} (d_A = {:.4f}, d_B = {:.4f}: mean |x_box - L/2| / (L/2), 1/2 "
                       "uniform); profiles' overlap {:.4f}\n",
                       format_estimate(r.segregation_index), r.segregation_d_a, r.segregation_d_b, r.profile_overlap);
  const auto th = mixture_theory(s);
  const auto& balance = th["mixture_balance"];
  if (!balance["T_A_over_T_B"].is_null())
    out += fmt::format("  theory (mixture balance): T_A = {:.6g}, T_B = {:.6g}, T_A/T_B = {:.4f}, E* = {:.6g}\n",
                       balance["T_A"].get<double>(), balance["T_B"].get<double>(), balance["T_A_over_T_B"].get<double>(),
                       balance["E_star"].get<double>());
  else if (balance.contains("not_applicable"))
    out += fmt::format("  theory (mixture balance): not applicable ({})\n",
                       theory::joined(balance["not_applicable"].get<std::vector<std::string>>()));
  else
    out += fmt::format("  theory (mixture balance): no solution ({})\n", balance.value("message", ""));
  if (th.contains("homogeneous_cooling") && !th["homogeneous_cooling"]["T_A_over_T_B"].is_null())
    out += fmt::format("  homogeneous cooling (Garzo-Dufty, not driven; for reference): T_A/T_B = {:.4f}\n",
                       th["homogeneous_cooling"]["T_A_over_T_B"].get<double>());
  return out;
}

}  // namespace

namespace {
// Where the wall time went, as summary.json's "timing" has it.
std::string timing_line(const RunTiming& t) {
  std::string out = fmt::format("where: event loop {:.2f} s, cycle table and means {:.2f}, samples and outputs {:.2f}, "
                                "histograms {:.2f}, end-of-run statistics {:.2f}",
                                t.event_loop, t.cycle_table, t.samples, t.histograms, t.end_of_run);
  if (t.checkpoints > 0) out += fmt::format(", checkpoints {:.2f}", t.checkpoints);
  if (t.rendering > 0)
    out += fmt::format(", waiting for pictures {:.2f}, energy chart {:.2f}; picture thread: rendering {:.2f}, encoding {:.2f}",
                       t.picture_wait, t.energy_chart, t.rendering, t.encoding);
  out += fmt::format("; other {:.2f}", t.other);
  if (t.writing > 0) out += fmt::format("; writer thread: timeseries.csv and run.h5 {:.2f}", t.writing);
  return out;
}
}  // namespace

std::string run_report(const RunResult& r) {
  const Scene& s = r.scene;
  std::string out = fmt::format("{}: N = {}, rho = {}, eps = {}, lambda = {} (L = {:.4g}, v_w = {:.4g})\n", s.name, s.n,
                                s.rho, s.restitution.eps, s.amplitude(), s.box_side(),
                                BoxMotion(s.law, s.amplitude(), s.phase).wall_speed());
  const std::string note = r.steady_note.empty() ? no_means_reason(r) : r.steady_note;
  out += fmt::format("status: {}{}\n", r.status_text(), note.empty() ? "" : " — " + note);
  if (r.status == RunStatus::Interrupted)
    out += fmt::format("checkpoint: {} (continue with `shaker run --resume {}`)\n",
                       (r.scene.out_dir / "checkpoint.h5").string(), r.scene.out_dir.string());
  out += fmt::format("cycles: {} equilibration + {} averaging", r.equilibration_cycles, r.averaging_cycles);
  if (r.averaging_restarts > 0)
    out += fmt::format(" (averaging restarted {}: MSER found a longer warm-up)",
                       r.averaging_restarts == 1 ? std::string("once") : fmt::format("{} times", r.averaging_restarts));
  if (r.equilibration_time == 0)
    out += fmt::format(" (x-energy fraction steady from its first {}-cycle window)", r.equilibration_window);
  else if (r.equilibration_time > 0)
    out += fmt::format(" (x-energy fraction settled after {:.0f} cycles, in its {}-cycle running mean)",
                       r.equilibration_time, r.equilibration_window);
  else if (r.steady && r.equilibration_window == 0)
    out += fmt::format(" (x-energy fraction too noisy for an equilibration time within {:g})", s.equilibration_tolerance);
  out += "\n";
  if (r.steady) {
    out += "steady-state means over whole cycles (standard errors by blocking):\n";
    const char* rows[][2] = {{"E*", "E"}, {"T*", "T"}, {"E_xx*", "E_xx"}, {"E_yy*", "E_yy"}, {"E_zz*", "E_zz"},
                             {"Gamma", "Gamma"}, {"E_rot*", "E_rot"}, {"E_rx*", "E_rx"}, {"E_ry*", "E_ry"},
                             {"E_rz*", "E_rz"}, {"Gamma_rot", "Gamma_rot"}, {"E_rot/E_tr", "rot_over_trans"},
                             {"Z (virial)", "Z_virial"}};
    bool any_unresolved = false;
    for (const auto& row : rows) {
      auto it = r.means.find(row[1]);
      if (it == r.means.end()) continue;
      const std::string key = row[1];
      const bool rotational = key.rfind("E_r", 0) == 0 || key == "Gamma_rot" || key == "rot_over_trans";
      if (rotational && !s.rough()) continue;
      if (std::string(row[1]) == "Z_virial" && s.law != ShakerLaw::None) continue;
      out += fmt::format("  {:<11} {}\n", row[0], format_estimate(it->second));
      any_unresolved = any_unresolved || it->second.flagged();
    }
    if (any_unresolved) out += fmt::format("  {}\n", kUnresolvedNote);
    if (s.mixture()) out += species_block(r);
    const auto th = theory_predictions(s);
    const auto reasons = [&](const char* m) { return th[m].value("not_applicable", nlohmann::json()); };
    if (!reasons("paper").is_null() && reasons("paper") == reasons("balance")) {
      out += fmt::format("  theory: not applicable ({})\n",
                         theory::joined(reasons("paper").get<std::vector<std::string>>()));
    } else {
      for (const char* m : {"paper", "balance"})
        if (!th[m]["E_star"].is_null())
          out += fmt::format("  theory ({}): E* = {:.6g}, T* = {:.6g}\n", m, th[m]["E_star"].get<double>(),
                             th[m]["T_star"].get<double>());
        else if (!reasons(m).is_null())
          out += fmt::format("  theory ({}): not applicable ({})\n", m,
                             theory::joined(reasons(m).get<std::vector<std::string>>()));
    }
  }
  const auto& c = r.counts;
  out += fmt::format("collisions: {} pair, {} x-wall ({} on-coming, {} off-going{}), {} lateral; {:.1f} per sphere while averaging\n",
                     c.pair, c.wall_x_low + c.wall_x_high, c.oncoming, c.offgoing,
                     c.paper_double ? fmt::format(", {} by rule 3c", c.paper_double) : "", c.wall_lateral,
                     2.0 * r.counts_averaging.pair / s.n);
  // The rest of the wall time goes to sampling and the outputs (pictures, run.h5, CSVs).
  const std::string engine = r.engine_seconds > 0 ? fmt::format("; in the event loop {:.2f} s ({:.3g} collisions/s)",
                                                                r.engine_seconds, r.engine_collisions_per_second())
                                                  : "";
  out += fmt::format("wall time: {:.2f} s ({:.3g} collisions/s){}\n", r.wall_seconds, r.collisions_per_second, engine);
  out += "  " + timing_line(r.timing) + "\n";
  out += fmt::format("output: {}\n", s.out_dir.string());
  return out;
}

// A CSV field as RFC 4180 has it: quoted when it holds a comma, a quote or a line break
// (a sweep's labels join its keys with commas; a failed run's status is a message).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

namespace {
// Sweeps with rough points get the rotational columns too.
bool any_rough(const std::vector<SweepRow>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const SweepRow& row) { return row.result.scene.rough(); });
}
// The swept keys the Markdown table gives a column of their own, in the order they first appear:
// all but those its fixed columns already show.
std::vector<std::string> swept_columns(const std::vector<SweepRow>& rows, bool rough) {
  std::vector<std::string> fixed = {"system.N", "shaker.lambda", "system.rho"};
  if (rough) fixed.insert(fixed.end(), {"system.beta", "system.beta_w"});
  std::vector<std::string> keys;
  for (const auto& row : rows)
    for (const auto& [key, value] : row.varied)
      if (std::find(fixed.begin(), fixed.end(), key) == fixed.end() && std::find(keys.begin(), keys.end(), key) == keys.end())
        keys.push_back(key);
  return keys;
}
// A column's heading: the key's last part (eps for system.eps), or the whole key where two swept
// keys share that part (system.eps_w and species.A.eps_w).
std::string column_heading(const std::string& key, const std::vector<std::string>& keys) {
  auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  const auto shared = std::count_if(keys.begin(), keys.end(), [&](const std::string& k) { return last(k) == last(key); });
  return shared > 1 ? key : last(key);
}
}  // namespace

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  const bool rough = any_rough(rows);
  std::string out = "label,N,lambda,rho,eps,";
  if (rough) out += "beta,beta_w,";
  out += "E,E_err,T,T_err,E_xx,E_xx_err,E_yy,E_yy_err,E_zz,E_zz_err,Gamma,Gamma_err,";
  if (rough) out += "E_rot,E_rot_err,Gamma_rot,Gamma_rot_err,rot_over_trans,rot_over_trans_err,";
  out += "pair_collisions,collisions_per_sphere,cycles,wall_seconds,status,unresolved_errors\n";
  for (const auto& row : rows) {
    const RunResult& r = row.result;
    out += fmt::format("{},{},{},{},{}", csv_field(row.label), r.scene.n, r.scene.amplitude(), r.scene.rho, r.scene.restitution.eps);
    if (rough) out += fmt::format(",{},{}", r.scene.restitution.beta, r.scene.restitution.beta_w);
    std::vector<const char*> keys = {"E", "T", "E_xx", "E_yy", "E_zz", "Gamma"};
    if (rough) keys.insert(keys.end(), {"E_rot", "Gamma_rot", "rot_over_trans"});
    std::string unresolved_keys;  // the errors that blocking did not resolve, ';'-separated
    for (const char* k : keys) {
      auto it = r.means.find(k);
      if (r.steady && it != r.means.end()) {
        out += fmt::format(",{:.10g},{:.3g}", it->second.mean, it->second.error);
        if (it->second.flagged()) {
          if (!unresolved_keys.empty()) unresolved_keys += ';';
          unresolved_keys += k;
        }
      } else {
        out += ",,";
      }
    }
    out += fmt::format(",{},{:.1f},{},{:.2f},{},{}\n", r.counts.pair, 2.0 * r.counts_averaging.pair / r.scene.n,
                       r.cycles_total, r.wall_seconds, csv_field(r.status_text()), unresolved_keys);
  }
  return out;
}

std::string sweep_markdown(const std::vector<SweepRow>& rows, const std::string& title) {
  std::string out = "# " + title + "\n\n";
  out += "Steady-state means over whole cycles (exact time averages) with standard errors (docs/model.md). E_ii* are lab-frame (the paper's);\n"
         "E_com,xx* is the x energy about the centre-of-mass velocity, which removes the bulk motion with the box.\n"
         "E*(balance) is the balance model's prediction (docs/theory.md).\n\n";
  const bool rough = any_rough(rows);
  if (rough)
    out += "Rough points: β, β_w the tangential restitutions; E_rot* the rotational energy per sphere, Γ_rot its\n"
           "equipartition ratio 3 (E_ry + E_rz) / (2 E_rot), E_rot/E_tr the ratio of rotational to translational energy.\n"
           "E* and T* are then the total energy and the translational temperature (2/3) E_tr*.\n\n";
  const auto swept = swept_columns(rows, rough);
  std::string swept_heading, swept_rule;
  for (const auto& key : swept) {
    swept_heading += fmt::format(" {} |", column_heading(key, swept));  // (" " + string trips GCC 12 -Wrestrict)
    swept_rule += "---|";
  }
  out += std::string("| run | N | λ | ρ |") + (rough ? " β | β_w |" : "") + swept_heading + " E* | T* | E_xx* | E_yy* | E_zz* | Γ |" +
         (rough ? " E_rot* | Γ_rot | E_rot/E_tr |" : "") +
         " E_com,xx* | E*(balance) | collisions (averaging) | per sphere | cycles (eq. + av.) | wall s | status |\n";
  out += std::string("|---|---|---|---|") + (rough ? "---|---|" : "") + swept_rule + "---|---|---|---|---|---|" +
         (rough ? "---|---|---|" : "") + "---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const RunResult& r = row.result;
    const auto th = theory_predictions(r.scene);
    const std::string balance = th.is_null() || th["balance"]["E_star"].is_null()
                                    ? "—" : fmt::format("{:.4g}", th["balance"]["E_star"].get<double>());
    const std::string restitution =
        rough ? fmt::format(" {:g} | {:g} |", r.scene.restitution.beta, r.scene.restitution.beta_w) : "";
    const std::string rotation = rough ? fmt::format(" {} | {} | {} |", mean_or_dash(r, "E_rot"), mean_or_dash(r, "Gamma_rot"),
                                                     mean_or_dash(r, "rot_over_trans"))
                                       : "";
    std::string swept_values;
    for (const auto& key : swept) {
      const auto it = std::find_if(row.varied.begin(), row.varied.end(), [&](const auto& kv) { return kv.first == key; });
      swept_values += " " + (it != row.varied.end() ? it->second : std::string("—")) + " |";
    }
    out += fmt::format("| {} | {} | {:g} | {:g} |{}{} {} | {} | {} | {} | {} | {} |{} {} | {} | {} | {:.0f} | {} + {} | {:.1f} | {} |\n",
                       row.label, r.scene.n, r.scene.amplitude(), r.scene.rho, restitution, swept_values, mean_or_dash(r, "E"),
                       mean_or_dash(r, "T"), mean_or_dash(r, "E_xx"), mean_or_dash(r, "E_yy"),
                       mean_or_dash(r, "E_zz"), mean_or_dash(r, "Gamma"), rotation, mean_or_dash(r, "E_com_xx"), balance,
                       r.counts_averaging.pair,
                       2.0 * r.counts_averaging.pair / r.scene.n, r.equilibration_cycles, r.averaging_cycles,
                       r.wall_seconds, r.status_text());
  }
  const bool any_unresolved = std::any_of(rows.begin(), rows.end(), [](const SweepRow& row) {
    return unresolved(row.result, {"E", "T", "E_xx", "E_yy", "E_zz", "Gamma", "E_com_xx", "E_rot", "Gamma_rot", "rot_over_trans"});
  });
  if (any_unresolved) out += fmt::format("\n{}.\n", kUnresolvedNote);
  return out;
}

}  // namespace shaker

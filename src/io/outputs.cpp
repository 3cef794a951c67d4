#include "io/outputs.hpp"

#include "io/theory_inputs.hpp"

#include <sys/statvfs.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "io/species_outputs.hpp"
#include "shaker/theory.hpp"
#include "shaker/version.hpp"

namespace shaker {

void ensure_free_space(const std::filesystem::path& file, std::size_t bytes) {
  struct statvfs fs;
  if (statvfs(file.parent_path().c_str(), &fs) != 0) return;  // unknown: let the write itself tell
  if (static_cast<double>(fs.f_bavail) * fs.f_frsize < static_cast<double>(bytes + kDiskReserve))
    throw std::runtime_error(fmt::format("cannot write '{}': the disk is full (less than {} MiB free)",
                                         file.string(), kDiskReserve >> 20));
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);  // no half file left behind, and the space back
      throw std::runtime_error(fmt::format("cannot write '{}' (disk full or folder not writable?)", path.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp.string(), path.string(), ec.message()));
}

// ---------------------------------------------------------------- timeseries.csv

TimeSeriesWriter::TimeSeriesWriter(const Scene& scene)
    : enabled_(scene.timeseries), rough_(scene.rough()), path_(scene.out_dir / "timeseries.csv"),
      tmp_(scene.out_dir / "timeseries.csv.tmp") {
  if (!enabled_) return;
  out_.open(tmp_);
  if (!out_) throw std::runtime_error(fmt::format("cannot write '{}'", tmp_.string()));
  out_ << "time,box_x,box_v,E,E_xx,E_yy,E_zz,E_box_xx,E_com_xx,Gamma";
  if (rough_) out_ << ",E_rx,E_ry,E_rz";
  out_ << ",pair_collisions,wall_collisions\n";
  out_.precision(10);
}

TimeSeriesWriter::TimeSeriesWriter(const Scene& scene, std::uint64_t bytes)
    : enabled_(scene.timeseries), rough_(scene.rough()), path_(scene.out_dir / "timeseries.csv"),
      tmp_(scene.out_dir / "timeseries.csv.tmp") {
  if (!enabled_) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  // An interrupted run renamed its file into place; a killed one left the temporary file.
  if (!fs::exists(tmp_, ec) && fs::exists(path_, ec)) fs::rename(path_, tmp_, ec);
  const auto size = fs::file_size(tmp_, ec);
  if (ec || size < bytes)
    throw std::runtime_error(fmt::format("cannot resume '{}': it holds {} bytes, the checkpoint expects at least {}",
                                         path_.string(), ec ? 0 : size, bytes));
  fs::resize_file(tmp_, bytes, ec);
  out_.open(tmp_, std::ios::in | std::ios::out);  // no truncation; tellp() counts from the start
  out_.seekp(static_cast<std::streamoff>(bytes));
  if (ec || !out_) throw std::runtime_error(fmt::format("cannot write '{}'", tmp_.string()));
  out_.precision(10);
}

std::uint64_t TimeSeriesWriter::flush() {
  if (!enabled_) return 0;
  out_.flush();
  if (!out_) throw std::runtime_error(fmt::format("cannot write '{}' (disk full?)", tmp_.string()));
  return static_cast<std::uint64_t>(out_.tellp());
}

namespace {
// Appends `value` as the stream wrote it at precision 10 (printf's %.10g), and a separator.
void put(std::string& row, double value, char separator) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value, std::chars_format::general, 10).ptr;
  row.append(text, end);
  row.push_back(separator);
}
void put(std::string& row, std::uint64_t value, char separator) {
  char text[24];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  row.append(text, end);
  row.push_back(separator);
}
}  // namespace

void TimeSeriesWriter::sample(const EnergySample& e, const CollisionCounts& c) {
  if (!enabled_) return;
  if (++rows_ % 64 == 0) ensure_free_space(tmp_, 64 * 256);  // a statvfs per 64 rows of < 256 bytes
  row_.clear();
  for (double v : {e.time, e.box_x, e.box_v, e.total(), e.lab.x(), e.lab.y(), e.lab.z(), e.box.x(), e.com.x(), e.gamma()})
    put(row_, v, ',');
  if (rough_)
    for (double v : {e.rot.x(), e.rot.y(), e.rot.z()}) put(row_, v, ',');
  put(row_, c.pair, ',');
  put(row_, c.wall_x_low + c.wall_x_high + c.wall_lateral, '\n');
  out_.write(row_.data(), static_cast<std::streamsize>(row_.size()));
}

void TimeSeriesWriter::close() {
  if (!enabled_ || !out_.is_open()) return;
  out_.close();
  if (!out_) throw std::runtime_error(fmt::format("cannot write '{}' (disk full?)", tmp_.string()));
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}': {}", tmp_.string(), ec.message()));
}

// ---------------------------------------------------------------- summary.json and tables

namespace {

// The error is the larger of blocking's and the autocorrelation sum's, both kept beside it.
nlohmann::json estimate_json(const Estimate& e) {
  nlohmann::json j{{"mean", e.mean},
                   {"error", e.error},
                   {"cycles", e.count},
                   {"blocks", e.blocks},
                   {"resolved", e.resolved},
                   {"blocking_error", e.blocking_error},
                   {"autocorrelation_error", e.autocorrelation_error},
                   {"tau", e.tau},
                   {"tau_error", e.tau_error},
                   {"window", e.window},
                   {"errors_agree", e.errors_agree}};
  if (!e.resolved) j["unresolved"] = std::string(e.unresolved_reason());
  return j;
}

// CollisionCounts::values() order.
constexpr const char* kCountNames[] = {"pair",         "wall_x_low",   "wall_x_high",    "oncoming",     "offgoing",
                                       "paper_double", "wall_lateral", "cell_crossings", "stale_events", "tc_elastic"};

nlohmann::json counts_json(const CollisionCounts& c) {
  nlohmann::json j;
  const auto values = c.values();
  for (std::size_t k = 0; k < values.size(); ++k) j[kCountNames[k]] = values[k];
  return j;
}

CollisionCounts counts_from_json(const nlohmann::json& j) {
  std::vector<std::uint64_t> values;
  for (const char* name : kCountNames) values.push_back(j.at(name).get<std::uint64_t>());
  return CollisionCounts::from_values(values);
}

Estimate estimate_from_json(const nlohmann::json& j) {
  Estimate e;
  e.mean = j.at("mean").get<double>();
  e.error = j.at("error").get<double>();
  e.count = j.at("cycles").get<std::size_t>();
  e.blocks = j.at("blocks").get<std::size_t>();
  e.resolved = j.at("resolved").get<bool>();
  e.blocking_error = j.value("blocking_error", e.error);
  e.autocorrelation_error = j.value("autocorrelation_error", 0.0);
  e.tau = j.value("tau", 0.5);
  e.tau_error = j.value("tau_error", 0.0);
  e.window = j.value("window", std::size_t{0});
  e.errors_agree = j.value("errors_agree", true);
  return e;
}

}  // namespace

// `quantity` names what is binned in the header comment, `column` the first column.
std::string histogram_csv(const Histogram& h, const char* quantity, const char* column, long from, long to) {
  std::ostringstream os;
  os.precision(10);
  const int bins = static_cast<int>(h.counts[0].size());
  const double width = (h.hi - h.lo) / bins;
  double mean[3], var[3];
  for (int d = 0; d < 3; ++d) {
    mean[d] = h.sum[d] / h.weight;
    var[d] = h.sum2[d] / h.weight - mean[d] * mean[d];
  }
  os << "# " << quantity << " densities per axis, time-weighted over cycles " << from << " to " << to
     << " of the averaging period, beside the Maxwell-Boltzmann density of the same mean and variance\n";
  for (int d = 0; d < 3; ++d) {
    const double m4 = h.sum4[d] / h.weight;
    const double m2 = h.sum2[d] / h.weight;
    // Excess kurtosis about zero-mean; the mean is ~0 for y, z and for x in a symmetric box.
    const double kurt = m4 / (m2 * m2) - 3.0;
    os << fmt::format("# axis {}: mean {:.6g}, variance {:.6g}, excess kurtosis {:.4f}, outside range {:.6g} "
                      "sphere-cycles\n",
                      "xyz"[d], mean[d], var[d], kurt, h.outside[d]);
  }
  os << column << ",p_x,p_y,p_z,mb_x,mb_y,mb_z\n";
  for (int b = 0; b < bins; ++b) {
    const double v = h.lo + (b + 0.5) * width;
    os << v;
    for (int d = 0; d < 3; ++d) os << ',' << h.counts[d][b] / (h.weight * width);
    for (int d = 0; d < 3; ++d)
      os << ',' << std::exp(-(v - mean[d]) * (v - mean[d]) / (2 * var[d])) / std::sqrt(2 * std::numbers::pi * var[d]);
    os << '\n';
  }
  return os.str();
}

nlohmann::json theory_predictions(const Scene& s) {
  const theory::Conditions conditions = theory_conditions(s);
  nlohmann::json j;
  for (auto [model, name] : {std::pair{theory::Model::Paper, "paper"}, std::pair{theory::Model::Balance, "balance"}}) {
    if (const auto reasons = theory::not_applicable(model, conditions); !reasons.empty()) {
      j[name] = nlohmann::json{{"E_star", nullptr}, {"T_star", nullptr}, {"not_applicable", reasons}};
      continue;
    }
    const theory::Solution sol = theory::solve_energy(model, s.rho, s.restitution.eps, s.amplitude(), s.n,
                                                      conditions.eps_w, conditions.lateral_walls);
    j[name] = sol.found ? nlohmann::json{{"E_star", sol.E_star}, {"T_star", sol.T_star}}
                        : nlohmann::json{{"E_star", nullptr}, {"message", sol.message}};
  }
  return j;
}

std::string no_means_reason(const RunResult& r) {
  if (r.status != RunStatus::Ok || r.steady || !r.steady_note.empty() || r.averaging_cycles >= 2) return {};
  return fmt::format("no steady-state means: {} averaged cycle{}, and a mean with an error needs at least 2 "
                     "(raise schedule.averaging_cycles)",
                     r.averaging_cycles, r.averaging_cycles == 1 ? "" : "s");
}

nlohmann::json summary_json(const RunResult& r) {
  const Scene& s = r.scene;
  nlohmann::json j;
  j["shaker_version"] = version;
  j["scene"] = {{"name", s.name}, {"file", s.source.string()}, {"settings", run_settings(s)}};
  j["parameters"] = {{"N", s.n},          {"rho", s.rho},           {"eps", s.restitution.eps},
                     {"eps_w", s.restitution.eps_w}, {"beta", s.restitution.beta}, {"beta_w", s.restitution.beta_w},
                     {"q", s.restitution.q}, {"lambda", s.amplitude()}, {"law", name_of(s.law)},
                     {"x_boundary", name_of(s.x_boundary)}, {"lateral", name_of(s.lateral)},
                     {"wall_rule", name_of(s.wall_rule)},
                     {"seed", s.seed}, {"samples_per_cycle", s.samples_per_cycle}};
  const BoxMotion box(s.law, s.amplitude(), s.phase);
  j["derived"] = {{"box_side", s.box_side()},
                  {"packing_fraction", s.mixture() ? s.packing_fraction() : std::numbers::pi * s.rho / 6},
                  {"wall_speed", box.wall_speed()},
                  {"path_length", std::cbrt(1.0 / s.rho)},
                  {"lambda_over_path_length", s.amplitude() * std::cbrt(s.rho)}};
  j["status"] = r.status_text();
  j["steady"] = r.steady;
  if (!r.steady_note.empty()) j["note"] = r.steady_note;
  else if (const std::string why = no_means_reason(r); !why.empty()) j["note"] = why;
  j["cycles"] = {{"total", r.cycles_total}, {"equilibration", r.equilibration_cycles}, {"averaging", r.averaging_cycles}};
  j["averaging_restarts"] = r.averaging_restarts;
  // Velocity histograms and profiles cover whole cycles from here on (the first averaged one,
  // or the first kept snapshot after an averaging restart).
  if (r.distributions_from_cycle >= 0) j["distributions_from_cycle"] = r.distributions_from_cycle;
  j["equilibration_time"] = r.equilibration_time >= 0 ? nlohmann::json(r.equilibration_time) : nlohmann::json();
  j["equilibration_window"] = r.equilibration_window > 0 ? nlohmann::json(r.equilibration_window) : nlohmann::json();
  nlohmann::json means = nlohmann::json::object();
  if (r.steady)
    for (const auto& [name, e] : r.means) means[name] = estimate_json(e);
  j["means"] = means;
  j["collisions"] = counts_json(r.counts);
  j["collisions_averaging"] = counts_json(r.counts_averaging);
  j["collisions_per_sphere_averaging"] = 2.0 * r.counts_averaging.pair / static_cast<double>(s.n);
  j["wall_seconds"] = r.wall_seconds;
  j["collisions_per_second"] = r.collisions_per_second;
  j["engine_seconds"] = r.engine_seconds;
  j["engine_collisions_per_second"] =
      r.engine_seconds > 0 ? nlohmann::json(r.engine_collisions_per_second()) : nlohmann::json();
  // Where the wall time went (see RunTiming); rendering and encoding on their own thread.
  const RunTiming& t = r.timing;
  j["timing"] = {{"event_loop_seconds", t.event_loop},       {"cycle_table_and_means_seconds", t.cycle_table},
                 {"samples_and_outputs_seconds", t.samples}, {"histograms_and_profiles_seconds", t.histograms},
                 {"checkpoints_seconds", t.checkpoints},     {"picture_wait_seconds", t.picture_wait},
                 {"energy_chart_seconds", t.energy_chart},   {"end_of_run_statistics_seconds", t.end_of_run},
                 {"other_seconds", t.other},                 {"rendering_seconds", t.rendering},
                 {"encoding_seconds", t.encoding},           {"writing_seconds", t.writing}};
  j["theory"] = theory_predictions(s);
  if (s.mixture()) {
    j["species"] = species_json(r);
    j["theory"].update(mixture_theory(s));
  }
  if (r.energy_chart) {
    j["pictures"]["energy_fractions"] = r.energy_chart_error.empty() ? nlohmann::json("energy_fractions.png") : nlohmann::json();
    if (!r.energy_chart_error.empty()) j["pictures"]["energy_fractions_error"] = r.energy_chart_error;
  }
  return j;
}

RunResult result_from_summary(const nlohmann::json& summary, const Scene& scene) {
  RunResult r;
  r.scene = scene;
  r.set_status_text(summary.at("status").get<std::string>());
  r.steady = summary.at("steady").get<bool>();
  if (summary.contains("note")) r.steady_note = summary["note"].get<std::string>();
  const auto& cycles = summary.at("cycles");
  r.cycles_total = cycles.at("total").get<long>();
  r.equilibration_cycles = cycles.at("equilibration").get<long>();
  r.averaging_cycles = cycles.at("averaging").get<long>();
  r.averaging_restarts = summary.at("averaging_restarts").get<int>();
  if (!summary.at("equilibration_time").is_null()) r.equilibration_time = summary["equilibration_time"].get<double>();
  if (summary.contains("equilibration_window") && !summary["equilibration_window"].is_null())
    r.equilibration_window = summary["equilibration_window"].get<long>();
  for (const auto& [name, e] : summary.at("means").items()) r.means[name] = estimate_from_json(e);
  r.counts = counts_from_json(summary.at("collisions"));
  r.counts_averaging = counts_from_json(summary.at("collisions_averaging"));
  r.wall_seconds = summary.at("wall_seconds").get<double>();
  r.collisions_per_second = summary.at("collisions_per_second").get<double>();
  if (summary.contains("engine_seconds")) r.engine_seconds = summary["engine_seconds"].get<double>();
  return r;
}

void write_run_outputs(const RunResult& r) {
  const auto& dir = r.scene.out_dir;
  write_file_atomic(dir / "summary.json", summary_json(r).dump(2) + "\n");
  if (!r.cycles.empty()) {
    // By to_chars, as timeseries.csv: the bytes of %.10g at a third of the cost (run 26 has 16 000 rows).
    std::string text = "cycle";
    for (const auto& [name, v] : r.cycles.front()) text.append(1, ',').append(name);
    text += '\n';
    for (std::size_t c = 0; c < r.cycles.size(); ++c) {
      put(text, static_cast<std::uint64_t>(c + 1), ',');
      for (const auto& [name, v] : r.cycles[c]) put(text, v, ',');
      text.back() = '\n';
    }
    write_file_atomic(dir / "cycles.csv", text);
  }
  if (!r.means.empty()) {
    // The blocking curve behind each error, to see its plateau (or that it has none).
    std::ostringstream os;
    os.precision(10);
    os << "observable,block_cycles,blocks,error,chosen\n";
    for (const auto& [name, e] : r.means)
      for (std::size_t k = 0; k < e.curve.size(); ++k)
        os << name << ',' << e.curve[k].block << ',' << e.curve[k].blocks << ',' << e.curve[k].error << ','
           << (static_cast<int>(k) == e.block_level ? 1 : 0) << '\n';
    write_file_atomic(dir / "blocking.csv", os.str());
  }
  if (r.scene.histograms && r.velocity_lab.weight > 0) {
    write_file_atomic(dir / "velocity_lab.csv", histogram_csv(r.velocity_lab, "velocity", "v", r.distributions_from_cycle, r.cycles_total));
    write_file_atomic(dir / "velocity_box.csv", histogram_csv(r.velocity_box, "velocity", "v", r.distributions_from_cycle, r.cycles_total));
    if (r.angular_velocity.weight > 0)
      write_file_atomic(dir / "angular_velocity.csv", histogram_csv(r.angular_velocity, "angular velocity", "w", r.distributions_from_cycle, r.cycles_total));
  }
  if (!r.profiles.empty()) {
    std::ostringstream os;
    os << "x_box,density,E_xx,E_yy,E_zz\n";
    const double L = r.scene.box_side();
    for (std::size_t b = 0; b < r.profiles.size(); ++b) {
      os << (b + 0.5) * L / r.profiles.size();
      for (double v : r.profiles[b]) os << ',' << v;
      os << '\n';
    }
    write_file_atomic(dir / "profiles.csv", os.str());
  }
  if (r.scene.mixture()) write_species_outputs(r);
}

}  // namespace shaker

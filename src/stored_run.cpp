#include "shaker/stored_run.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "run_state.hpp"
#include "shaker/checkpoint.hpp"
#include "shaker/version.hpp"

namespace shaker {

namespace {

CollisionCounts counts_from(const nlohmann::json& j) {
  CollisionCounts c;
  c.pair = j.at("pair").get<std::uint64_t>();
  c.wall_x_low = j.at("wall_x_low").get<std::uint64_t>();
  c.wall_x_high = j.at("wall_x_high").get<std::uint64_t>();
  c.oncoming = j.at("oncoming").get<std::uint64_t>();
  c.offgoing = j.at("offgoing").get<std::uint64_t>();
  c.paper_double = j.at("paper_double").get<std::uint64_t>();
  c.wall_lateral = j.at("wall_lateral").get<std::uint64_t>();
  c.cell_crossings = j.at("cell_crossings").get<std::uint64_t>();
  c.stale = j.at("stale_events").get<std::uint64_t>();
  c.tc_elastic = j.at("tc_elastic").get<std::uint64_t>();
  return c;
}

}  // namespace

RunResult result_from_summary(const nlohmann::json& summary, const Scene& scene) {
  RunResult r;
  r.scene = scene;
  r.status = summary.at("status").get<std::string>();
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
  for (const auto& [name, e] : summary.at("means").items())
    r.means[name] = {e.at("mean").get<double>(), e.at("error").get<double>(), e.at("cycles").get<std::size_t>(), 0,
                     e.at("blocks").get<std::size_t>(), e.at("resolved").get<bool>()};
  r.counts = counts_from(summary.at("collisions"));
  r.counts_averaging = counts_from(summary.at("collisions_averaging"));
  r.wall_seconds = summary.at("wall_seconds").get<double>();
  r.collisions_per_second = summary.at("collisions_per_second").get<double>();
  return r;
}

StoredRun find_stored_run(const Scene& scene, RunResult& finished) {
  const auto summary_path = scene.out_dir / "summary.json";
  const auto checkpoint_path = scene.out_dir / "checkpoint.h5";
  const auto wanted = run_settings(scene);
  if (std::filesystem::exists(checkpoint_path)) {
    try {
      const CheckpointReader in(checkpoint_path);
      if (in.get_text("version") == version &&
          run_settings(scene_of_checkpoint(in, checkpoint_path.string())) == wanted)
        return StoredRun::Interrupted;
    } catch (const std::exception&) {
    }
    return StoredRun::None;  // another scene's, another version's, or damaged: run afresh
  }
  std::ifstream in(summary_path);
  if (!in) return StoredRun::None;
  try {
    const auto summary = nlohmann::json::parse(in);
    const std::string status = summary.at("status").get<std::string>();
    if (status != "ok" && status != "not steady") return StoredRun::None;
    const auto& stored = summary.at("scene").at("settings");
    if (stored.get<std::vector<std::string>>() != wanted) return StoredRun::None;
    finished = result_from_summary(summary, scene);
    return StoredRun::Finished;
  } catch (const std::exception&) {
    return StoredRun::None;  // half a file, not JSON, or from before summaries kept the settings
  }
}

}  // namespace shaker

#include "sweep_command.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/outputs.hpp"
#include "replica_tables.hpp"
#include "report.hpp"
#include "run/stored_run.hpp"
#include "run/sweep.hpp"
#include "run_options.hpp"
#include "shaker/version.hpp"
#include "slurm.hpp"
#include "sweep_state.hpp"

namespace shaker {

namespace {

// `sweep --table` replaces what is above this line of the file and keeps what follows it.
const char* const kTableMarker = "<!-- shaker sweep --table rewrites what is above this line and keeps what follows -->";

struct SweepOptions {
  RunOptions run;
  int jobs = 1;
  std::string table;
  bool resume = false;     // keep the points their folders hold, continue the interrupted ones
  double stop_after = -1;  // each point stops as if interrupted after this many cycles
  bool slurm = false;      // submit as a Slurm job array instead of running here
  SlurmOptions slurm_options;
  long long point = -1;    // run this point alone (an array task does)
  bool status = false, collect = false;
};

SweepOptions& options() {
  static SweepOptions o;
  return o;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app) {
  SweepOptions& so = options();
  auto* sweep = app.add_subcommand("sweep", "run every point of a scene whose keys hold lists; write one combined table");
  add_run_options(sweep, so.run);
  sweep->add_option("-j,--jobs", so.jobs, "points run at once")->check(CLI::Range(1, 256));
  sweep->add_flag("--resume", so.resume,
                  "keep every point whose folder holds a finished run of exactly that point (summary.json), continue "
                  "every interrupted one from its checkpoint.h5, bit for bit, and run the rest");
  sweep->add_option("--stop-after", so.stop_after,
                    "stop each point as if interrupted once this many cycles have run in all (continue with --resume)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--table", so.table,
                    fmt::format("also write the Markdown table to this file (e.g. docs/results/table1.md), keeping "
                                "whatever follows a line '{}' in it",
                                kTableMarker));

  auto* slurm = sweep->add_flag("--slurm", so.slurm,
                                "write the sweep's plan and a Slurm job-array script (one task per point not yet done) "
                                "into <out>/slurm/ and submit it with sbatch (docs/slurm-sweeps.md)");
  SlurmOptions& sl = so.slurm_options;
  sweep->add_option("--partition", sl.partition, "with --slurm: the partition (sbatch --partition)")->needs(slurm);
  sweep->add_option("--time", sl.time,
                    "with --slurm: each task's time limit (MM, HH:MM:SS, D-HH:MM:SS); a point still running is "
                    "warned before it, writes its checkpoint and requeues its task, which continues it")
      ->needs(slurm);
  sweep->add_option("--max-parallel", sl.max_parallel, "with --slurm: at most this many tasks at once")
      ->check(CLI::PositiveNumber)
      ->needs(slurm);
  sweep->add_option("--account", sl.account, "with --slurm: the account to charge (sbatch --account)")->needs(slurm);
  sweep->add_option("--sbatch-arg", sl.sbatch_args,
                    "with --slurm: one more sbatch option for the script, e.g. --sbatch-arg=--mem=2G (repeatable)")
      ->needs(slurm);
  sweep->add_flag("--dry-run", sl.dry_run, "with --slurm: write the plan and the script, submit nothing")->needs(slurm);
  auto* point = sweep->add_option("--point", so.point,
                                  "run point I alone (0-based, as in slurm/plan.tsv), continuing it from its checkpoint "
                                  "if it has one; in a Slurm array task, a warning (USR1) checkpoints and requeues it")
                    ->check(CLI::NonNegativeNumber);
  auto* status = sweep->add_flag("--status", so.status,
                                 "print each point's state (done, running, interrupted, failed, pending) from the "
                                 "folders, and from squeue for the sweep's Slurm jobs");
  auto* collect = sweep->add_flag("--collect", so.collect,
                                  "write sweep.csv, sweep.md (and --table) from the points' folders, running nothing");
  std::vector<CLI::Option*> modes = {slurm, point, status, collect};
  for (auto* a : modes)
    for (auto* b : modes)
      if (a != b) a->excludes(b);
  for (const char* local : {"--jobs", "--resume"})
    for (auto* mode : modes) mode->excludes(local);
  for (auto* mode : {slurm, point, status}) mode->excludes("--table");
  for (auto* mode : {slurm, status, collect}) mode->excludes("--stop-after");
  return sweep;
}

namespace {

// A point's line in the log: "rho=0.2: resumed, ok E* = ... Gamma = ... (1.2 s)".
std::string point_line(const std::string& label, const PointRun& point) {
  const auto& r = point.result;
  auto it = r.means.find("E");
  const char* how = point.found == StoredRun::Finished      ? "kept "
                    : point.found == StoredRun::Interrupted ? "resumed, "
                                                            : "";
  return fmt::format("{}: {}{} E* = {} Gamma = {} ({:.1f} s)", label, how, r.status_text(),
                     r.steady && it != r.means.end() ? format_estimate(it->second) : "—",
                     r.steady && r.means.count("Gamma") ? format_estimate(r.means.at("Gamma")) : "—", r.wall_seconds);
}

struct Sweep {
  std::vector<SweepPoint> points;
  std::filesystem::path base;   // the sweep's folder: sweep.csv, sweep.md, slurm/
  std::filesystem::path slurm;  // base/slurm: plan, script, jobs, task logs
};

Sweep load_sweep(const RunOptions& o) {
  Sweep s;
  s.points = load_scene(o.scene, overrides(o));
  s.base = s.points.size() > 1 ? s.points.front().scene.out_dir.parent_path() : s.points.front().scene.out_dir;
  s.slurm = s.base / "slurm";
  return s;
}

// sweep.csv, sweep.md and the --table file; `header` is the --table file's first line.
void write_tables(const Sweep& sweep, const std::vector<SweepRow>& rows, const std::string& table,
                  const std::string& header) {
  const std::string title = fmt::format("{} ({} points)", sweep.points.front().scene.name, sweep.points.size());
  const std::string md = sweep_markdown(rows, title) + replicas_markdown(rows);
  write_file_atomic(sweep.base / "sweep.csv", sweep_csv(rows));
  write_file_atomic(sweep.base / "sweep.md", md);
  if (const std::string replicas = replicas_csv(rows); !replicas.empty()) write_file_atomic(sweep.base / "replicas.csv", replicas);
  if (!table.empty()) {
    // What a person wrote below the marker survives the rewrite; the table above it is replaced.
    std::string kept;
    if (std::ifstream old(table); old) {
      const std::string text((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
      if (const auto at = text.find(kTableMarker); at != std::string::npos) kept = "\n" + text.substr(at);
    }
    write_file_atomic(table, header + md + kept);
  }
  std::cout << md << fmt::format("\nwritten: {}, {}{}\n", (sweep.base / "sweep.csv").string(),
                                 (sweep.base / "sweep.md").string(), table.empty() ? "" : ", " + table);
}

std::string set_text(const RunOptions& o) {
  return o.sets.empty() ? "" : " with --set " + fmt::format("{}", fmt::join(o.sets, " --set "));
}

int run_here(const SweepOptions& so, std::atomic<bool>& stop) {
  const RunOptions& o = so.run;
  const Sweep sweep = load_sweep(o);
  const auto& points = sweep.points;
  std::vector<Scene> scenes;
  for (const auto& p : points) scenes.push_back(p.scene);
  std::size_t kept = 0;
  SweepRunOptions run;
  run.jobs = so.jobs;
  run.reuse = so.resume ? Reuse::Continue : Reuse::None;
  run.stop = &stop;
  run.stop_after_cycles = so.stop_after;
  run.done = [&](const PointRun& point, std::size_t finished) {
    kept += point.found == StoredRun::Finished;
    std::cerr << fmt::format("[{}/{}] {}\n", finished, points.size(), point_line(points[point.index].label, point));
  };
  const auto sweep_start = std::chrono::steady_clock::now();
  const auto runs = run_points(scenes, run);
  std::vector<SweepRow> rows(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) rows[p] = {points[p].label, runs[p].result, points[p].varied};
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
  const std::string header = fmt::format(
      "<!-- written by `shaker sweep {} -j {}{} --table {}`{}; shaker {}; {} points{} in {:.1f} s wall time on {} cores -->\n",
      o.scene, so.jobs, so.resume ? " --resume" : "", so.table, set_text(o), version, points.size(),
      kept ? fmt::format(" ({} kept from earlier runs, whose own times are in the table)", kept) : "", total,
      std::thread::hardware_concurrency());
  write_tables(sweep, rows, so.table, header);
  const bool interrupted =
      std::any_of(rows.begin(), rows.end(), [](const auto& row) { return row.result.status == RunStatus::Interrupted; });
  return stop || interrupted ? 130 : 0;
}

// The Slurm jobs this sweep submitted, oldest first: slurm/jobs.tsv (job id, points, time).
std::vector<std::string> submitted_jobs(const Sweep& sweep) {
  std::vector<std::string> ids;
  std::ifstream in(sweep.slurm / "jobs.tsv");
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!line.empty()) ids.push_back(line.substr(0, line.find('\t')));
  return ids;
}

// Each point's state: its folder's, but running or queued as Slurm says where its folder holds
// no finished or failed run.
std::vector<PointStatus> sweep_status(const Sweep& sweep, std::map<std::size_t, std::string>& queue) {
  queue = queued_tasks(submitted_jobs(sweep));
  std::vector<PointStatus> states;
  for (std::size_t p = 0; p < sweep.points.size(); ++p) {
    states.push_back(point_status(sweep.points[p].scene));
    auto& st = states.back();
    const auto it = queue.find(p);
    if (it != queue.end() && st.state != PointState::Done && st.state != PointState::Failed &&
        (it->second == "RUNNING" || it->second == "COMPLETING" || it->second == "CONFIGURING"))
      st.state = PointState::Running;
  }
  return states;
}

std::string absolute_text(const std::filesystem::path& path) { return std::filesystem::absolute(path).lexically_normal().string(); }

int submit(const SweepOptions& so) {
  const RunOptions& o = so.run;
  const Sweep sweep = load_sweep(o);
  const SlurmOptions& sl = so.slurm_options;
  if (!sl.time.empty()) slurm_time_seconds(sl.time);  // a bad --time is an error before anything is written
  for (const auto& path : {absolute_text(sweep.base), std::filesystem::current_path().string()})
    if (path.find_first_of(" \t\n\"'\\") != std::string::npos)
      throw std::runtime_error(fmt::format("--slurm: '{}' holds a space or quote, which #SBATCH lines cannot hold", path));

  std::map<std::size_t, std::string> queue;
  const auto states = sweep_status(sweep, queue);
  std::vector<std::size_t> tasks, queued;
  std::size_t done = 0, failed = 0;
  for (std::size_t p = 0; p < states.size(); ++p) {
    if (states[p].state == PointState::Done) ++done;
    else if (states[p].state == PointState::Failed) ++failed;
    else if (queue.count(p)) queued.push_back(p);  // a second task would write the same folder
    else tasks.push_back(p);
  }
  std::filesystem::create_directories(sweep.slurm);
  write_plan(sweep.slurm / "plan.tsv", sweep.points);
  const std::string summary = fmt::format("{} points: {} done, {} failed (not run again: see --status), {} queued already",
                                          sweep.points.size(), done, failed, queued.size());
  if (tasks.empty()) {
    std::cout << fmt::format("{}; nothing to submit\nplan: {}\n", summary, (sweep.slurm / "plan.tsv").string());
    return 0;
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  ArrayScript script;
  script.name = "shaker-" + sweep.points.front().scene.name;
  script.tasks = tasks;
  script.logs = absolute_text(sweep.slurm);
  script.workdir = std::filesystem::current_path();
  script.command = {ec ? std::string("shaker") : exe.string(), "sweep", absolute_text(o.scene)};
  for (const auto& set : o.sets) script.command.insert(script.command.end(), {"--set", set});
  if (o.seed >= 0) script.command.insert(script.command.end(), {"--seed", std::to_string(o.seed)});
  if (o.check) script.command.push_back("--check-overlaps");
  script.command.insert(script.command.end(), {"--out", absolute_text(sweep.base), "--point"});
  const auto script_file = sweep.slurm / "sweep.sbatch";
  write_file_atomic(script_file, array_script(script, sl));
  std::filesystem::permissions(script_file, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec,
                               std::filesystem::perm_options::add, ec);
  std::cout << fmt::format("{}; {} to run: {}\nplan: {}\nscript: {}\n", summary, tasks.size(), index_ranges(tasks),
                           (sweep.slurm / "plan.tsv").string(), script_file.string());
  if (sl.dry_run) {
    std::cout << fmt::format("not submitted (--dry-run): submit with `sbatch {}`\n", script_file.string());
    return 0;
  }
  const std::string id = sbatch(script_file);
  // The job's id for --status; only the submitting command writes this file.
  std::string jobs;
  if (std::ifstream old(sweep.slurm / "jobs.tsv"); old)
    jobs.assign(std::istreambuf_iterator<char>(old), std::istreambuf_iterator<char>());
  if (jobs.empty()) jobs = "job\tpoints\tsubmitted\n";
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", std::localtime(&now));
  jobs += fmt::format("{}\t{}\t{}\n", id, index_ranges(tasks), when);
  write_file_atomic(sweep.slurm / "jobs.tsv", jobs);
  std::string same = "shaker sweep " + shell_word(o.scene);
  for (const auto& set : o.sets) same += " --set " + shell_word(set);
  if (o.seed >= 0) same += fmt::format(" --seed {}", o.seed);
  if (!o.out.empty()) same += " --out " + shell_word(o.out);
  std::cout << fmt::format("submitted job {}: follow it with `{} --status`, then `{} --collect`\n", id, same, same);
  return 0;
}

// USR1: Slurm's warning before the time limit (--signal=B:USR1@T).
std::atomic<bool>* stop_flag = nullptr;
std::atomic<bool> warned{false};
void on_warning(int) {
  warned = true;
  if (stop_flag) *stop_flag = true;
}

int run_one_point(const SweepOptions& so, std::atomic<bool>& stop) {
  stop_flag = &stop;
  std::signal(SIGUSR1, on_warning);
  const Sweep sweep = load_sweep(so.run);
  const auto n = sweep.points.size();
  if (so.point < 0 || static_cast<std::size_t>(so.point) >= n)
    throw std::runtime_error(fmt::format("--point: {} is not a point of {}, whose {} point{} are 0 to {}", so.point,
                                         so.run.scene, n, n == 1 ? "" : "s", n - 1));
  const std::size_t index = static_cast<std::size_t>(so.point);
  const SweepPoint& point = sweep.points[index];
  // The plan the array was submitted with must still be this sweep's.
  const auto plan = sweep.slurm / "plan.tsv";
  const auto labels = plan_labels(plan);
  if (!labels.empty() && (labels.size() != n || labels[index] != point.label))
    throw std::runtime_error(fmt::format("{}: point {} is '{}' there but '{}' in {} now: the scene changed since the plan "
                                         "was written (submit again with --slurm)",
                                         plan.string(), index, index < labels.size() ? labels[index] : "(none)",
                                         point.label, so.run.scene));
  clear_failed(point.scene);
  SweepRunOptions run;
  run.reuse = Reuse::Continue;
  run.stop = &stop;
  run.stop_after_cycles = so.stop_after;
  const PointRun result = run_points({point.scene}, run).front();
  std::cerr << fmt::format("[point {} of {}] {}\n", index, n,
                           result.started ? point_line(point.label, result) : point.label + ": stopped before it started");
  if (result.result.status == RunStatus::Failed) {
    mark_failed(point.scene, result.result.failure);
    return 2;
  }
  if (result.result.status != RunStatus::Interrupted) return 0;
  if (!warned) return 130;
  std::string why;
  const bool requeued = requeue_this_task(why);
  std::cerr << fmt::format("[point {} of {}] warned of the time limit: checkpoint written; {}\n", index, n, why);
  return requeued ? 0 : 130;
}

int print_status(const SweepOptions& so) {
  const Sweep sweep = load_sweep(so.run);
  std::map<std::size_t, std::string> queue;
  const auto states = sweep_status(sweep, queue);
  std::map<PointState, std::size_t> counts;
  std::cout << "point\tstate\tlabel\tnote\n";
  for (std::size_t p = 0; p < states.size(); ++p) {
    const auto& st = states[p];
    ++counts[st.state];
    std::string note;
    const auto q = queue.find(p);
    if (st.state == PointState::Done) note = st.result.status_text();
    else if (st.state == PointState::Failed) note = st.result.failure;
    else if (q != queue.end()) note = "Slurm: " + q->second;
    else if (st.state == PointState::Interrupted) note = "checkpoint.h5: continues where it stopped";
    std::cout << fmt::format("{}\t{}\t{}\t{}\n", p, name_of(st.state), sweep.points[p].label, note);
  }
  std::vector<std::string> parts;
  for (const auto& [state, count] : counts) parts.push_back(fmt::format("{} {}", count, name_of(state)));
  std::cout << fmt::format("{} points: {}\n", states.size(), fmt::join(parts, ", "));
  return 0;
}

int collect(const SweepOptions& so) {
  const Sweep sweep = load_sweep(so.run);
  std::map<std::size_t, std::string> queue;
  const auto states = sweep_status(sweep, queue);
  std::vector<SweepRow> rows;
  std::size_t done = 0, failed = 0;
  for (std::size_t p = 0; p < states.size(); ++p) {
    rows.push_back({sweep.points[p].label, states[p].result, sweep.points[p].varied});
    done += states[p].state == PointState::Done;
    if (states[p].state == PointState::Failed) {
      ++failed;
      std::cerr << fmt::format("{}: failed: {}\n", sweep.points[p].label, states[p].result.failure);
    }
  }
  const std::size_t open = states.size() - done - failed;
  const std::string header = fmt::format(
      "<!-- written by `shaker sweep {} --collect --table {}`{}; shaker {}; {} points: {} done, {} failed, {} not finished "
      "(their own wall times are in the table) -->\n",
      so.run.scene, so.table, set_text(so.run), version, states.size(), done, failed, open);
  write_tables(sweep, rows, so.table, header);
  if (open) std::cerr << fmt::format("{} of {} points not finished yet (see --status)\n", open, states.size());
  return open ? 130 : 0;
}

}  // namespace

int run_sweep_command(std::atomic<bool>& stop) {
  const SweepOptions& so = options();
  if (so.slurm) return submit(so);
  if (so.point >= 0) return run_one_point(so, stop);
  if (so.status) return print_status(so);
  if (so.collect) return collect(so);
  return run_here(so, stop);
}

}  // namespace shaker

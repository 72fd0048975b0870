// `runout study STUDY.toml -o OUT`: every case of a study file (config/study_file.hpp), one
// `runout run` each into OUT/cases/<id>/, then OUT/cases.csv and OUT/cases.md, one row a case.
//
// Resumable: a case whose metrics.json exists for the same configuration (config hash) and that
// finished (or failed, by this same revision of runout, in the time loop or before it:
// study_case.json) is kept and skipped; one with a checkpoint of an interrupted or killed run
// is resumed from it (docs/checkpoint.md); any other is run afresh. So the same command after a
// Ctrl-C, a crash or a changed study goes on where it stopped and reruns only what changed.
//
// Parallel over MPI ranks (ARCHITECTURE.md, "Scale"): `mpirun -n N runout study ...` gives each
// rank a fixed share of the cases, balanced by their estimated cost (point-updates), the longest
// first (each rank then runs its share cheapest first); the ranks share nothing but the file
// system, the lock of OUT that rank 0 holds for them all (StudyLock, its outcome broadcast) and a
// reduction before rank 0 writes the tables. Without a launcher runout does not start MPI and runs every case itself.
// The ranks and the lock: study_ranks.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "app/cpu_time.hpp"
#include "app/revision.hpp"
#include "app/study_ranks.hpp"
#include "app/errors.hpp"
#include "config/site_config.hpp"
#include "config/site_schema.hpp"
#include "config/study_file.hpp"
#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;

struct PlannedCase {
  config::StudyCase study_case;
  std::vector<std::string> overrides;  // the case's, with the command line's laid over them (config::laid_over)
  std::string config_hash;
  double cost = 0.0;                   // estimated point-updates to the end time
  int rank = -1;                       // the rank that runs it; -1: not selected (--group)
  bool selected = true;
};

// done: finished with this configuration; failed: failed with it (in the time loop or before it),
// by this revision of runout, which would fail it again; both are kept.
enum class CaseState { done, failed, resumable, fresh };

// A JSON file of a case's folder, or null when it is missing or unreadable.
nlohmann::json json_of(const fs::path& file) {
  try {
    std::ifstream in(file);
    if (in) return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    // unreadable: as if missing
  }
  return nullptr;
}

// OUT/cases/<id>/study_case.json, written after each run of the case (record_case).
constexpr const char* study_case_name = "study_case.json";

// Whether study_case.json says the case's last run ended with `exit_status` for this configuration
// without writing metrics.json: a failure or a Ctrl-C in the relaxation, before release.
bool ended_before_release(const nlohmann::json& recorded, const std::string& config_hash, int exit_status) {
  return recorded.is_object() && recorded.value("config_hash", "") == config_hash &&
         recorded.value("exit_status", -1) == exit_status;
}

// `kept_note`, for a case kept as done: what the log says when another runout ran it (the study
// keys its cases on the configuration alone, so a case run by other code is kept too);
// `earlier_cost`, for a case to resume: what its sessions cost up to the checkpoint.
CaseState state_of(const fs::path& folder, const std::string& config_hash, std::string* kept_note = nullptr,
                   io::RunCost* earlier_cost = nullptr) {
  const fs::path metrics = folder / "metrics.json";
  if (fs::exists(metrics)) {
    try {
      std::ifstream in(metrics);
      const nlohmann::json json = nlohmann::json::parse(in);
      const auto& provenance = json.at("provenance");
      const std::string stop_reason = json.at("stop_reason");
      const std::string version = provenance.value("runout_version", "");
      const std::string revision = provenance.value("git_revision", "");
      // A failed case is kept only while the same runout would fail it again.
      const bool failed = stop_reason.rfind("simulation failed", 0) == 0;
      if (provenance.at("config_hash") == config_hash && stop_reason != "interrupted" &&
          (!failed || revision == git_revision())) {
        if (kept_note && written_by_another_runout(version, revision)) {
          *kept_note = " (run by runout " + version + " (" + revision + "), not by this " + version_text() +
                       ": the same configuration, perhaps not the same code; delete " + folder.string() +
                       " to run it with this one)";
        }
        return failed ? CaseState::failed : CaseState::done;
      }
    } catch (const std::exception&) {
      // unreadable metrics: the case is run again
    }
  }
  const fs::path checkpoint = folder / "checkpoint.h5";
  if (fs::exists(checkpoint)) {
    try {
      const io::Checkpoint saved = io::read_checkpoint(checkpoint);
      if (saved.provenance.config_hash == config_hash &&
          (saved.status == io::RunStatus::running || saved.status == io::RunStatus::interrupted)) {
        if (earlier_cost) *earlier_cost = saved.cost;
        return CaseState::resumable;
      }
    } catch (const io::CheckpointError&) {
      // damaged, or of another format version: run afresh
    }
  }
  if (!fs::exists(metrics)) {
    const nlohmann::json recorded = json_of(folder / study_case_name);
    if (ended_before_release(recorded, config_hash, exit_simulation_failed) &&
        recorded.value("git_revision", "") == git_revision()) {
      return CaseState::failed;
    }
  }
  return CaseState::fresh;
}

// OUT/cases/<id>/study_case.json: what the case cost (a resumed case: its sessions' cost up to the
// checkpoint it resumed from, and this session's), how its run ended, and the configuration it ran
// with (what cases.csv lists of a case not selected).
void record_case(const fs::path& case_folder, const io::RunCost& cost, const io::RunCost& session, int rank,
                 bool resumed, int exit_status, const PlannedCase& entry) {
  if (!fs::is_directory(case_folder)) return;  // the run stopped before it wrote anything
  nlohmann::json json = {{"wall_time_s", cost.wall_s},
                         {"cpu_time_s", cost.cpu_s},
                         {"sessions", cost.sessions},
                         {"wall_time_this_session_s", session.wall_s},
                         {"cpu_time_this_session_s", session.cpu_s},
                         {"rank", rank},
                         {"host", host_name()},
                         {"resumed", resumed},
                         {"exit_status", exit_status},
                         {"config_hash", entry.config_hash},
                         {"git_revision", git_revision()},
                         {"study_overrides", entry.study_case.overrides},  // the study file's, for this case
                         {"overrides", entry.overrides}};                  // with the command line's --set
  io::write_text_atomically(case_folder / study_case_name, json.dump(2) + "\n");
}

bool contains(const std::vector<std::string>& words, const std::string& word) {
  return std::find(words.begin(), words.end(), word) != words.end();
}

// What --group and --case name must exist, and a case named must lie in a group named: checked
// before any case is loaded, so that a typo is reported at once, with the closest case's id.
void check_selection(const config::StudyConfig& study, const StudyOptions& options) {
  const std::string file = study.file.string();
  std::vector<std::string> groups, ids;
  for (const auto& c : study.cases) {
    if (!contains(groups, c.group)) groups.push_back(c.group);
    ids.push_back(c.id);
  }
  for (const auto& group : options.groups) {
    if (contains(groups, group)) continue;
    std::string names;
    for (const auto& name : groups) names += (names.empty() ? " " : ", ") + name;
    throw InputError("study " + file + " has no group '" + group + "'; its groups:" + names);
  }
  for (const auto& id : options.cases) {
    const auto known = std::find_if(study.cases.begin(), study.cases.end(),
                                    [&](const config::StudyCase& c) { return c.id == id; });
    if (known == study.cases.end()) {
      const auto matches = config::schema::closest_matches(id, ids, 1);
      throw InputError("study " + file + " has no case '" + id + "'" +
                       (matches.empty() ? "" : "; did you mean '" + matches[0] + "'?") + " (`runout study " + file +
                       " --list` prints every case)");
    }
    if (!options.groups.empty() && !contains(options.groups, known->group)) {
      throw InputError("study " + file + ": case '" + id + "' is in group '" + known->group +
                       "', which --group leaves out: give its group too, or no --group");
    }
  }
}

// Every case of the study validated and costed before anything is written (a bad case stops the
// study, status 2, with the case named, and OUT untouched); those of --group and --case selected.
// The tables list them all, so that a study run group by group ends with one table.
std::vector<PlannedCase> plan(const config::StudyConfig& study, const StudyOptions& options) {
  check_selection(study, options);
  std::vector<PlannedCase> planned;
  for (const auto& study_case : study.cases) {
    const bool selected = (options.groups.empty() || contains(options.groups, study_case.group)) &&
                          (options.cases.empty() || contains(options.cases, study_case.id));
    // The command line's --set applies to the cases it runs; one not selected is the study's own
    // (or, in the tables, what it last ran with: as_last_run).
    PlannedCase entry{study_case, selected ? config::laid_over(study_case.overrides, options.overrides) : study_case.overrides,
                      "", 0.0, -1, selected};
    try {
      const config::SiteConfig site = config::load_site(study.site, entry.overrides);
      const domain::Scene scene = domain::build_scene(site);
      const core::Simulation simulation(scene);
      entry.config_hash = site.config_hash;
      entry.cost = std::ceil(site.solver.end_time / simulation.time_step_estimate()) *
                   static_cast<double>(simulation.points().size());
    } catch (const std::exception& error) {  // ConfigError, GeometryError, ...: the case named
      throw InputError("study " + study.file.string() + ", case " + study_case.id + ": " + error.what());
    }
    planned.push_back(std::move(entry));
  }
  return planned;
}

// A case not selected keeps, in the tables, the settings it last ran with (study_case.json: the
// study file's for it and the command line's --set laid over them), so that its row stays as it was
// (a study run group by group with a --set lists each group with it). Its configuration hash is
// that of those settings now: a site file edited since makes the row "stale", as it does a case
// the study file has changed since (whose own settings then stand).
void as_last_run(PlannedCase& entry, const config::StudyConfig& study, const fs::path& folder) {
  if (entry.selected) return;
  const nlohmann::json recorded = json_of(folder / "cases" / entry.study_case.id / study_case_name);
  if (!recorded.is_object() || !recorded.contains("study_overrides") || !recorded.contains("overrides")) return;
  try {
    if (recorded.at("study_overrides").get<std::vector<std::string>>() != entry.study_case.overrides) return;
    std::vector<std::string> overrides = recorded.at("overrides").get<std::vector<std::string>>();
    if (overrides == entry.overrides) return;  // no --set then: the study's own, as planned
    std::string config_hash = config::load_site(study.site, overrides).config_hash;
    entry.config_hash = std::move(config_hash);
    entry.overrides = std::move(overrides);
  } catch (const std::exception&) {
    // written by hand, damaged, or no longer a valid site: the study's own configuration stands
  }
}

// Longest processing time first: each case, costliest first, to the rank with the least work so
// far (ties to the lower rank). Every rank computes the same assignment from the same list.
void assign_ranks(std::vector<PlannedCase>& cases, int n_ranks) {
  std::vector<std::size_t> order;
  for (std::size_t index = 0; index < cases.size(); ++index) {
    if (cases[index].selected) order.push_back(index);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cases[a].cost > cases[b].cost; });
  std::vector<double> load(static_cast<std::size_t>(n_ranks), 0.0);
  for (std::size_t index : order) {
    const auto least = std::min_element(load.begin(), load.end()) - load.begin();
    cases[index].rank = static_cast<int>(least);
    load[static_cast<std::size_t>(least)] += cases[index].cost;
  }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : separator) + word;
  return out;
}

// The columns of cases.csv taken from each case's metrics.json (dotted: nested keys).
const std::vector<std::string> metric_columns = {
    "aspect_ratio", "H_ini_m", "L_ini_m", "L_fin_m", "delta_L_m", "reached_domain_end", "front_mass99_m",
    "L_fin_at_half_threshold_m", "L_fin_at_double_threshold_m", "fahrboeschung_deg", "H_fin_m", "H_fin_back_wall_m",
    "t_fin_s", "t_c_s", "normalised.delta_L_over_L_ini", "normalised.H_fin_over_L_ini",
    "normalised.t_fin_over_sqrt_L_ini_over_g", "volume_relative_change", "mass_relative_change", "n_points", "n_cells",
    "n_steps", "cell_size_m", "end_time_s", "wall_time_s", "performance.threads"};

std::string metric_text(const nlohmann::json& metrics, const std::string& dotted) {
  const nlohmann::json* node = &metrics;
  std::istringstream parts(dotted);
  for (std::string part; std::getline(parts, part, '.');) {
    if (!node->is_object() || !node->contains(part)) return "";
    node = &node->at(part);
  }
  if (node->is_number_integer()) return std::to_string(node->get<long long>());
  if (node->is_number()) {
    std::ostringstream number;
    number << std::setprecision(10) << node->get<double>();
    return number.str();
  }
  if (node->is_null()) return "";  // e.g. t_fin of a front that never stopped
  return node->dump();
}

// Whether a case's flow met the far end of its domain, which then bounded its runout (metrics.json;
// false for runs from before 2026-12-21, which did not record it).
bool reached_domain_end(const nlohmann::json& metrics) {
  const auto found = metrics.find("reached_domain_end");
  return found != metrics.end() && found->is_boolean() && found->get<bool>();
}

bool reached_domain_end(const fs::path& case_folder) {
  try {
    std::ifstream in(case_folder / "metrics.json");
    return in && reached_domain_end(nlohmann::json::parse(in));
  } catch (const std::exception&) {
    return false;
  }
}

// OUT/cases.csv and OUT/cases.md from what the cases' folders hold now.
void write_tables(const fs::path& folder, const std::vector<PlannedCase>& cases) {
  std::ostringstream csv;
  std::ostringstream markdown;
  csv << "case,group,label,status,stop_reason," << joined(metric_columns, ",") << ",cpu_time_s,sessions,overrides\n";
  markdown << "| case | status | a | delta_L (m) | H_fin (m) | t_fin (s) | volume change | points | steps | wall (s) |\n"
           << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& entry : cases) {
    const fs::path case_folder = folder / "cases" / entry.study_case.id;
    std::string status = "not run";
    std::string stop_reason;
    nlohmann::json metrics = nlohmann::json::object();
    const nlohmann::json recorded = json_of(case_folder / study_case_name);
    try {
      std::ifstream in(case_folder / "metrics.json");
      if (in) {
        metrics = nlohmann::json::parse(in);
        stop_reason = metrics.value("stop_reason", "");
        const bool same = metrics.at("provenance").at("config_hash") == entry.config_hash;
        status = !same ? "stale" : stop_reason == "interrupted"              ? "interrupted"
                               : stop_reason.rfind("simulation failed", 0) == 0 ? "failed"
                                                                                : "finished";
      } else if (ended_before_release(recorded, entry.config_hash, exit_simulation_failed)) {
        status = "failed";
        stop_reason = "simulation failed in the initial relaxation, before release (its run.log says why)";
      } else if (ended_before_release(recorded, entry.config_hash, exit_interrupted)) {
        status = "interrupted";
        stop_reason = "interrupted in the initial relaxation, before release";
      }
    } catch (const std::exception&) {
      status = "unreadable";
    }
    csv << csv_field(entry.study_case.id) << "," << csv_field(entry.study_case.group) << ","
        << csv_field(entry.study_case.label) << "," << status << "," << csv_field(stop_reason);
    for (const auto& column : metric_columns) csv << "," << csv_field(metric_text(metrics, column));
    // The run's own account of its cost where it has one (metrics.json, since checkpoint format 5:
    // every session, also one resumed by hand with `runout run --resume`), else the study's record
    // (a case that failed before release; runs of earlier versions, a resumed one's last session).
    const auto cost = [&](const char* key) {
      const std::string from_run = metric_text(metrics, key);
      return !from_run.empty() || !recorded.is_object() ? from_run : metric_text(recorded, key);
    };
    csv << "," << cost("cpu_time_s") << "," << cost("sessions") << "," << csv_field(joined(entry.overrides, ";")) << "\n";
    markdown << "| " << entry.study_case.id << " | " << status << " | " << metric_text(metrics, "aspect_ratio") << " | "
             << metric_text(metrics, "delta_L_m") << (reached_domain_end(metrics) ? " (the domain's end)" : "") << " | "
             << metric_text(metrics, "H_fin_m") << " | "
             << metric_text(metrics, "t_fin_s") << " | " << metric_text(metrics, "volume_relative_change") << " | "
             << metric_text(metrics, "n_points") << " | " << metric_text(metrics, "n_steps") << " | "
             << metric_text(metrics, "wall_time_s") << " |\n";
  }
  io::write_text_atomically(folder / "cases.csv", csv.str());
  io::write_text_atomically(folder / "cases.md", markdown.str());
}

const char* state_name(CaseState state) {
  switch (state) {
    case CaseState::done:
      return "done";
    case CaseState::failed:
      return "failed";
    case CaseState::resumable:
      return "to resume";
    default:
      return "to run";
  }
}

void print_plan(const config::StudyConfig& study, const std::vector<PlannedCase>& cases, const fs::path& folder) {
  double total = 0.0;
  std::size_t n_selected = 0;
  for (const auto& entry : cases) {
    if (entry.selected) total += entry.cost, ++n_selected;
  }
  std::cout << "study " << study.name << " (" << study.file.string() << "), site " << study.site.string() << ", "
            << n_selected << " cases selected of " << cases.size() << ", about " << std::setprecision(3) << total
            << " point-updates in all (estimated at the step at rest, as `runout check` does; runs stop earlier "
               "once at rest)\n";
  for (const auto& entry : cases) {
    if (!entry.selected) continue;
    std::cout << "  " << entry.study_case.id << "  rank " << entry.rank << "  " << std::setprecision(3) << entry.cost
              << " point-updates  " << state_name(state_of(folder / "cases" / entry.study_case.id, entry.config_hash))
              << "  " << joined(entry.overrides, " ") << "\n";
  }
}

// `every_rank_stopped`: set when every rank returns the same status having decided it together (no
// rank is left in a collective), so that run_study need not abort the others.
int study(const StudyOptions& options, const Ranks& ranks, bool& every_rank_stopped) {
  const config::StudyConfig study = config::load_study(options.study);
  std::vector<PlannedCase> cases = plan(study, options);
  assign_ranks(cases, ranks.size());
  const fs::path folder = options.output.empty() ? fs::path("out") / study.name : fs::path(options.output);
  if (const fs::file_status status = output_path_status(folder); fs::exists(status) && !fs::is_directory(status)) {
    throw InputError("output " + folder.string() + " exists and is not a folder");
  }
  if (options.list) {
    if (ranks.rank() == 0) print_plan(study, cases, folder);
    return exit_ok;
  }
  // Rank 0 holds the lock for all the ranks; they go on only when it has it, and stop together,
  // with its reason printed once, when it has not.
  std::unique_ptr<StudyLock> lock;
  std::string refusal;
  if (ranks.rank() == 0) {
    try {
      create_output_folder(folder);
      lock = std::make_unique<StudyLock>(folder);
      create_output_folder(folder / "cases");
    } catch (const InputError& error) {
      refusal = error.what();
    }
  }
  refusal = ranks.broadcast(refusal);
  if (!refusal.empty()) {
    if (ranks.rank() == 0) std::cerr << "error: " << refusal << "\n";
    every_rank_stopped = true;
    return exit_bad_input;
  }
  if (const char* hold = std::getenv("RUNOUT_DEBUG_STUDY_HOLD"); hold != nullptr && ranks.rank() == 0) {
    // A test's hook (study_command_test.cpp): holding the lock, wait (at most ten minutes) until
    // the file named exists, so that a second study can be started against this one.
    for (int k = 0; k < 30000 && !fs::exists(hold); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // What the cases not selected last ran with, read under the lock (another study may have run them).
  for (PlannedCase& entry : cases) as_last_run(entry, study, folder);

  int status = exit_ok;
  std::size_t position = 0;
  // The cheapest first, so that the first results come early; the costliest run last.
  std::vector<const PlannedCase*> queue;
  for (const auto& entry : cases) {
    if (entry.rank == ranks.rank()) queue.push_back(&entry);
  }
  std::stable_sort(queue.begin(), queue.end(), [](const PlannedCase* a, const PlannedCase* b) { return a->cost < b->cost; });
  for (const PlannedCase* next : queue) {
    const PlannedCase& entry = *next;
    ++position;
    const fs::path case_folder = folder / "cases" / entry.study_case.id;
    std::string kept_note;
    io::RunCost earlier;
    const CaseState state = state_of(case_folder, entry.config_hash, &kept_note, &earlier);
    std::ostringstream line;
    line << "[rank " << ranks.rank() << ", " << position << "/" << queue.size() << "] " << entry.study_case.id << ": ";
    if (state == CaseState::done || state == CaseState::failed) {
      std::cout << line.str() << (state == CaseState::done ? "done earlier, kept" : "failed earlier, kept (its run.log says why)")
                << kept_note << "\n" << std::flush;
      if (state == CaseState::failed) status = std::max(status, exit_simulation_failed);
      continue;
    }
    RunOptions run;
    run.site = study.site.string();
    run.overrides = entry.overrides;
    run.quiet = true;
    run.print_summary = false;
    run.command_line = options.command_line + " [case " + entry.study_case.id + "]";
    if (state == CaseState::resumable) {
      run.resume = case_folder.string();
    } else {
      // A case run again starts without the costs of its earlier run, which cases.csv would
      // otherwise list beside the new run's numbers until it ends.
      std::error_code ignored;
      fs::remove(case_folder / study_case_name, ignored);
      run.output = case_folder.string();
      run.overwrite = true;
    }
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    const int case_status = run_site(run);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const io::RunCost session{seconds, process_cpu_seconds() - cpu_start, 1};
    record_case(case_folder, earlier.and_then(session), session, ranks.rank(), state == CaseState::resumable,
                case_status, entry);
    line << (state == CaseState::resumable ? "resumed, " : "") << "exit status " << case_status << ", "
         << std::setprecision(3) << seconds << " s";
    if (reached_domain_end(case_folder)) line << "; the flow reached the end of its domain, which bounds its runout";
    std::cout << line.str() << "\n" << std::flush;
    // The tables so far (rank 0 sees the other ranks' finished cases too): progress to look at.
    if (ranks.rank() == 0) write_tables(folder, cases);
    if (case_status == exit_interrupted) {
      status = exit_interrupted;
      break;
    }
    if (case_status != exit_ok) status = std::max(status, exit_simulation_failed);
  }
  status = ranks.max(status);
  if (ranks.rank() == 0) {
    write_tables(folder, cases);
    std::cout << "runout study " << study.name << ": " << cases.size() << " cases -> " << (folder / "cases.csv").string()
              << ", " << (folder / "cases.md").string() << "\n";
    if (status == exit_interrupted) {
      std::cout << "interrupted: the same command continues where it stopped\n";
    } else if (status != exit_ok) {
      std::cout << "some cases failed (status column of cases.csv; their run.log says why)\n";
    }
  }
  return status;
}

}  // namespace

int run_study(const StudyOptions& options) {
  const Ranks ranks;
  bool every_rank_stopped = false;
  const int status = guarded([&] {
    config::reject_repeated_overrides(options.overrides);
    return study(options, ranks, every_rank_stopped);
  });
  if (ranks.size() > 1 && !every_rank_stopped && status != exit_ok && status != exit_simulation_failed &&
      status != exit_interrupted) {
    ranks.abort(status);
  }
  return status;
}

}  // namespace runout::app

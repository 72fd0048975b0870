// The `runout` command line.
//
//   runout run sites/step_collapse -o out/step          # simulate, write OUT (see docs/)
//   runout run sites/step_collapse --set step.aspect_ratio=10 --set grid.cell_size_m=0.01
//   runout run sites/step_collapse --resume out/step    # continue an interrupted run (docs/checkpoint.md)
//   runout check sites/step_collapse                    # validate and say what would run
//   runout study sites/step_collapse/validation.toml    # every case of a study (resumable;
//                                                       # parallel under mpirun -n N)
//
// Exit status: 0 done; 2 bad input (file, line, key and what is allowed are printed; nothing is
// written); 3 the simulation could not go on (the reason is printed and logged); 130 interrupted
// (SIGINT/SIGTERM: OUT/checkpoint.h5 is written first, and --resume OUT continues).
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "config/site_config.hpp"

int main(int argc, char** argv) {
  using namespace runout::app;
  CLI::App cli{"runout: rock avalanches and granular flows on a fixed grid with material points (MPM)"};
  cli.set_version_flag("--version", version_text());
  cli.require_subcommand(1);
  // An empty SITE or folder is more often an unset shell variable (-o "$OUT") than a wish: refused
  // (status 2), where -o "" would otherwise fall back on the default folder.
  const CLI::Validator named(
      [](const std::string& value) {
        return value.empty() ? std::string("an empty name (an unset shell variable?)") : std::string();
      },
      "", "NAMED");

  RunOptions run;
  auto* run_command = cli.add_subcommand("run", "Simulate a site and write its outputs");
  run_command->add_option("SITE", run.site, "Site folder (holding site.toml) or a .toml file")
      ->required()
      ->check(named);
  auto* output_option =
      run_command->add_option("-o,--output", run.output, "Output folder (default: out/<site name>)")->check(named);
  // Each --set, --group and --case takes one value (repeat the option for more), so that a SITE
  // written after them (runout run --set solver.fbar=false SITE) stays SITE.
  run_command->add_option("--set", run.overrides, "Override a site key: KEY=VALUE, e.g. step.height_m=1.0 (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  auto* overwrite_flag = run_command->add_flag("--overwrite", run.overwrite, "Replace the outputs of an earlier run in OUT");
  run_command
      ->add_option("--resume", run.resume,
                   "Continue the interrupted run whose outputs are in OUT from OUT/checkpoint.h5 (give the same "
                   "SITE and --set options)")
      ->type_name("OUT")
      ->check(named)
      ->excludes(output_option)
      ->excludes(overwrite_flag);
  run_command->add_flag("-q,--quiet", run.quiet, "No progress on stderr");

  CheckOptions check;
  auto* check_command = cli.add_subcommand("check", "Validate a site and print what would run");
  check_command->add_option("SITE", check.site, "Site folder (holding site.toml) or a .toml file")
      ->required()
      ->check(named);
  check_command->add_option("--set", check.overrides, "Override a site key: KEY=VALUE (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();

  StudyOptions study;
  auto* study_command = cli.add_subcommand(
      "study", "Run every case of a study file (resumable; parallel under mpirun) and tabulate them");
  study_command->add_option("STUDY", study.study, "Study file (.toml): a site and the groups of cases")
      ->required()
      ->check(named);
  study_command->add_option("-o,--output", study.output, "Output folder (default: out/<study name>)")->check(named);
  study_command->add_option("--group", study.groups, "Run only this group (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  study_command->add_option("--case", study.cases, "Run only this case, by its id as --list prints it (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  study_command->add_option("--set", study.overrides, "Override a site key in every case: KEY=VALUE (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  study_command->add_flag("--list", study.list, "Print the cases, their ranks, costs and state; run nothing");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = cli.exit(error);
    return status == 0 ? 0 : 2;
  }
  run.command_line = join_arguments(argc, argv);
  study.command_line = run.command_line;
  if (*run_command) return run_site(run);
  if (*check_command) return check_site(check);
  if (*study_command) return run_study(study);
  return 2;
}

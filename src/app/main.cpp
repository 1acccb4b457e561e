// ksph: the command line. Kokkos takes its own flags (--kokkos-threads=N or
// --kokkos-num-threads=N, whichever the linked Kokkos reads; --kokkos-device-id=N)
// first; CLI11 parses the rest.
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "app/default_scene.hpp"
#include "app/run_scene.hpp"
#include "app/wait_policy.hpp"
#include "core/kokkos_args.hpp"
#include "io/output_file.hpp"
#include "parallel/comm.hpp"

int main(int argc, char** argv) {
  ksph::apply_wait_policy(argv);        // may run the program again with the wait setting
  setenv("OMP_PROC_BIND", "false", 0);  // quiet Kokkos' binding advice unless the user chose
  // Kokkos also answers a bare --help with its own text: keep --help/-h for ksph,
  // give Kokkos the rest (it removes the --kokkos-* flags it takes).
  ksph::CommSession mpi(argc, argv);  // MPI under mpirun (before Kokkos: it may pick the GPU by rank)
  const ksph::Comm& comm = ksph::Comm::world();
  ksph::KokkosArgs kokkos_args(argc, argv);
  std::vector<char*> args;
  bool help = false;
  for (int a = 0; a < argc; ++a) {
    const std::string s = kokkos_args.argv()[a];
    if (a > 0 && (s == "--help" || s == "-h"))
      help = true;
    else
      args.push_back(kokkos_args.argv()[a]);
  }
  int kargc = static_cast<int>(args.size());
  Kokkos::ScopeGuard kokkos(kargc, args.data());
  args.resize(kargc);
  static char help_flag[] = "--help";
  if (help) args.push_back(help_flag);
  argc = static_cast<int>(args.size());
  argv = args.data();
  CLI::App app{"ksph: smoothed particle hydrodynamics on Kokkos (OpenMP or CUDA)", "ksph"};
  app.set_version_flag("--version", std::string("ksph 0.1.0 (") +
                                        (sizeof(ksph::Real) == 8 ? "double" : "float") +
                                        " precision), Kokkos " + std::to_string(KOKKOS_VERSION));
  app.require_subcommand(1);
  app.footer(
      "Kokkos flags (e.g. --kokkos-threads=2) go anywhere on the line.\nExit status: 0 success, 1 run "
      "failed, 2 bad input.");

  ksph::RunRequest req;
  auto* run = app.add_subcommand("run", "run a scene (no scene: the built-in Kelvin-Helmholtz default)");
  run->add_option("scene", req.scene_path, "scene file (inputs/*.toml)")->check(CLI::ExistingFile);
  run->add_option("--set", req.sets, "override a scene key, e.g. --set initial.n_left=800 (repeatable)");
  run->add_option("--out", req.out_dir, "output folder (default: the scene's output.dir)");
  run->add_option("--restart", req.restart, "continue from DIR/snapshot_NNNN.h5");
  run->add_option("--write-initial", req.write_initial,
                  "write the scene's initial conditions as a particle file (GADGET/SWIFT layout) and stop");

  auto* check = app.add_subcommand("check", "validate a scene file without running it");
  std::string check_path;
  std::vector<std::string> check_sets;
  check->add_option("scene", check_path, "scene file")->required()->check(CLI::ExistingFile);
  check->add_option("--set", check_sets, "override a scene key (repeatable)");

  auto* scenes = app.add_subcommand("scenes", "list the scene kinds");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (scenes->parsed()) {
      for (const auto& k : ksph::scene_kinds()) std::printf("%-18s %s\n", k.name, k.summary);
      return 0;
    }
    if (check->parsed()) {
      req = ksph::RunRequest{};
      req.scene_path = check_path;
      req.sets = check_sets;
      req.check_only = true;
    }
    if (req.scene_path.empty() && req.restart.empty()) req.scene_text = ksph::kDefaultSceneText;
    return ksph::run_scene(req);
  } catch (const ksph::SceneError& e) {  // every rank reads the same scene: every rank stops here
    if (comm.root()) std::fprintf(stderr, "ksph: error: %s\n", e.what());
    return 2;
  } catch (const ksph::RunFailure& e) {  // found by every rank together
    if (comm.root()) std::fprintf(stderr, "ksph: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    // perhaps one rank's alone: stop them all (a file the ranks wrote together
    // failed on every rank: each stops here)
    const auto* output = dynamic_cast<const ksph::OutputError*>(&e);
    if (comm.distributed() && !(output && output->every_rank)) {
      std::fprintf(stderr, "ksph: error: rank %d of %d: %s\n", comm.rank(), comm.size(), e.what());
      comm.abort(1);
    }
    if (comm.root()) std::fprintf(stderr, "ksph: error: %s\n", e.what());
    return 1;
  }
}

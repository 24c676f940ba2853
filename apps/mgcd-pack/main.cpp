// mgcd-pack: the DEM granular packing simulator (paper Sec. IV) on the multigrid contact
// detector. A TOML scenario in; a ParaView series, checkpoints and summary.json out. See --help,
// README "mgcd-pack" and pack_run.hpp for the order of work.
#include "app_main.hpp"
#include "pack_options.hpp"
#include "pack_run.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Packs spheres in a periodic box with a bottom wall (the paper's growing protocol, then "
      "settling under gravity) as the SCENARIO file says; writes a ParaView series, "
      "checkpoints and summary.json into the output folder.",
      "mgcd-pack"};
  app.set_version_flag("--version", MGCD_VERSION);
  mgcd::apps::PackArgs args;
  mgcd::apps::add_pack_options(app, args);
  return mgcd::apps::run_main("mgcd-pack", app, argc, argv, [&] {
    return mgcd::apps::run_pack(mgcd::apps::check_pack_options(app, args));
  });
}

// barrierdesign: engineering design tool for flexible debris-flow barriers.
// This file only builds the CLI tree and maps the library's typed errors to the exit codes of
// SPEC Sec. 4 (0 ok/PASS, 1 verdict FAIL, 2 bad input, 3 numerical failure, 4 interrupted).
#include <csignal>
#include <cstdio>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/fpenv.hpp"
#include "core/log.hpp"

namespace {
void on_signal(int) { bd::request_interrupt(); }
}  // namespace

int main(int argc, char** argv) {
  // Before the first OpenMP region, so that every solver thread inherits the mode.
  bd::core::flush_subnormals();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{"barrierdesign: coupled LBM-DEM-FEM design checks of flexible debris-flow barriers"};
  app.set_version_flag("--version", std::string("barrierdesign ") + BD_VERSION);
  app.require_subcommand(1);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors on stderr");
  app.add_flag("-v,--verbose", verbose, "Debug messages on stderr");
  app.parse_complete_callback([&] {
    bd::log::set_level(quiet ? bd::log::Level::warn : verbose ? bd::log::Level::debug : bd::log::Level::info);
  });

  bdapp::add_catalog(app);
  bdapp::add_validate(app);
  bdapp::add_schema(app);
#ifdef BD_SIM_COUPLED
  bdapp::add_run(app);
#ifdef BD_HAVE_REPORT
  bdapp::add_sweep(app);
  bdapp::add_compare(app);
  bdapp::add_study(app);
#endif
#endif
#ifdef BD_HAVE_RENDER
  bdapp::add_render(app);
#endif
#ifdef BD_HAVE_REPORT
  bdapp::add_report(app);
#endif
  bdapp::add_bench(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? bdapp::ok : bdapp::bad_input;
  } catch (const bdapp::ExitCode& e) {
    return e.code;
  } catch (const bd::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return bdapp::bad_input;
  } catch (const bd::NumericalError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return bdapp::numerical;
  } catch (const bd::Interrupted&) {
    std::fprintf(stderr, "interrupted: no result was written\n");
    return bdapp::interrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return bdapp::numerical;
  }
  return bdapp::ok;
}

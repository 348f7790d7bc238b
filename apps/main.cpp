// wavetank: one executable, git-style subcommands. Errors are caught here, once, and mapped
// to the exit codes of DESIGN.md: 0 ok, 2 bad input, 3 numerical failure, 1 internal error.

#include <gsl/gsl_errno.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>

#include "commands.hpp"
#include "core/error.hpp"

#ifndef WAVETANK_VERSION
#define WAVETANK_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace wavetank;
  // GSL's default handler calls abort(); every GSL call in src/ checks its status instead.
  gsl_set_error_handler_off();
  CLI::App app{
      "wavetank: waves, pile thickness and a digital twin of pancake-ice rafting "
      "experiments, compared with Dai et al. (2004)"};
  app.set_version_flag("--version", std::string("wavetank ") + WAVETANK_VERSION);
  app.require_subcommand(1);
  app::AppState state;
  app::register_predict(app, state);
  app::register_fit(app, state);
  app::register_waves(app, state);
  app::register_thickness(app, state);
  app::register_twin(app, state);
  app::register_campaign(app, state);
  app::register_study(app, state);
  app::register_synth(app, state);
  app::register_calibrate(app, state);
  app::register_sweep(app, state);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "wavetank: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "wavetank: numerical failure: %s\n", e.what());
    return kExitNumerical;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system cannot look at (too long, no permission, a loop): bad input, named.
    std::fprintf(stderr, "wavetank: error: %s: %s\n", e.path1().c_str(),
                 e.code().message().c_str());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "wavetank: internal error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavetank: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return state.exit_code;
}

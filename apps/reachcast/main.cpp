// reachcast: learn how people reach and predict reaching motions. See README.md.
#include <iostream>

#include "commands.hpp"
#include "reachcast/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "reachcast: learn how people reach from recorded motion and predict reaching motions"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "reachcast 0.1.0");
  reachcast::cli::add_inspect(app);
  reachcast::cli::add_joints(app);
  reachcast::cli::add_limits(app);
  reachcast::cli::add_features(app);
  reachcast::cli::add_predict(app);
  reachcast::cli::add_demo(app);
  reachcast::cli::add_learn(app);
  reachcast::cli::add_recovery(app);
  reachcast::cli::add_experiment(app);
  reachcast::cli::add_options_command(app);
  reachcast::cli::add_view(app);
  reachcast::cli::add_stream(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "reachcast: " << e.what() << " (see reachcast --help)\n";
    return reachcast::cli::kExitBadInput;
  } catch (const reachcast::InputError& e) {
    std::cerr << "reachcast: " << e.what() << "\n";
    return reachcast::cli::kExitBadInput;
  } catch (const reachcast::cli::UnusableResult& e) {
    std::cerr << "reachcast: " << e.message << "\n";
    return reachcast::cli::kExitUnusable;
  } catch (const std::exception& e) {
    std::cerr << "reachcast: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

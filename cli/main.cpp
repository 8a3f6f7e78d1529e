// The `sweep` CLI: every subcommand comes from the command registry (cli/command.h).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/plugin_loader.h"
#include "renderer/registry.h"

namespace {

bool is_number(const std::string& t) {
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size();
}

// --help shows each option's default and, for the numeric flags that are parsed strictly from text
// (renderer/text_numbers.h), NUMBER or X,Y rather than TEXT.
void describe_options(CLI::App& sub) {
  for (CLI::Option* opt : sub.get_options()) {
    if (opt->get_type_size() == 0 || opt->get_required()) continue;  // flags; required options
    // A command that set its own default text (e.g. "scene" for a sentinel) keeps it.
    if (opt->get_default_str().empty()) {
      opt->capture_default_str();
      if (opt->get_default_str() == "[]") opt->default_str("");
    }
    const std::string d = opt->get_default_str();
    if (opt->get_type_name() == "TEXT" && is_number(d)) opt->type_name("NUMBER");
    if (opt->get_type_name() == "TEXT" && d.find(',') != std::string::npos) opt->type_name("X,Y");
  }
  for (CLI::App* nested : sub.get_subcommands({})) describe_options(*nested);  // dataset plan, ...
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sweep;
  CLI::App app{"Sweep: a spectral path tracer for focus-sweep camera research"};
  app.set_version_flag("--version", std::string("sweep ") + SWEEP_VERSION);
  app.require_subcommand(1);
  auto& list = command_list();
  std::sort(list.begin(), list.end(), [](auto& a, auto& b) { return a.name < b.name; });
  if (!registration_conflicts().empty()) {
    std::fprintf(stderr, "sweep: internal error: %s is registered twice\n", registration_conflicts().front().c_str());
    return kExitInternal;
  }
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  // Every subcommand takes --plugin (renderer/plugin_loader.h), loaded before it runs, so a
  // plugin's bokeh or camera can be named by a scene or a flag of any command.
  std::vector<std::string> plugins;
  for (auto& c : list) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions.emplace_back(sub, c.setup(*sub));
    describe_options(*sub);
    // A command's own subcommands (dataset plan, render, ...) take it too, after their name.
    std::vector<CLI::App*> takers{sub};
    for (CLI::App* nested : sub->get_subcommands({})) takers.push_back(nested);
    // Each value is appended as it is parsed: options bound to one vector would each assign it,
    // and `dataset --plugin A status DS --plugin B` would lose A.
    for (CLI::App* a : takers)
      a->add_option("--plugin")
          ->description("Load a plugin library (a path, or a name searched in SWEEP_PLUGIN_PATH); repeatable")
          ->type_name("TEXT")
          ->each([&plugins](const std::string& v) { plugins.push_back(v); })
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error (CLI11 would add a second line of advice).
    std::fprintf(stderr, "sweep: error: %s (see sweep --help)\n", printable_line(e.what()).c_str());
    return kExitBadInput;
  }
  remove_temporaries_on_signals();
  try {
    for (auto& pl : plugins) load_plugin(pl, "", "--plugin " + pl);
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const InputError& e) {
    std::fprintf(stderr, "sweep: error: %s\n", printable_line(e.what()).c_str());
    return kExitBadInput;
  } catch (const std::exception& e) {
    // An input whose size no up-front check foresaw: still the input's doing, and one line. TBB
    // reports a worker thread it could not start (no address space for its stack) as a
    // runtime_error of this text, from whichever parallel loop first needed it: the same shortage.
    if (dynamic_cast<const std::bad_alloc*>(&e) || std::strstr(e.what(), "pthread_create has failed")) {
      std::fprintf(stderr, "sweep: error: not enough memory for this input\n");
      return kExitBadInput;
    }
    std::fprintf(stderr, "sweep: internal error: %s\n", printable_line(e.what()).c_str());
    return kExitInternal;
  }
  return kExitInternal;
}

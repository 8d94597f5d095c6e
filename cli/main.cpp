// multigrain: command-line entry point. Thin: parses, calls the libraries, prints. Exit codes:
// 0 success, 2 usage errors (unknown command, scene, problem or option; bad parameter values),
// 1 runtime failures.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "multigrain/common/build_info.hpp"

namespace {

/// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// "; did you mean 'x'?" for the closest candidate within a few edits, else "".
std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best.empty() ? "" : fmt::format("; did you mean '{}'?", best);
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

CLI::App* find_subcommand(CLI::App& app, const std::string& name) {
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  return nullptr;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// A parse error of the command-line library in our words: what was not recognised, what is
/// allowed, and the nearest match.
std::string explain(CLI::App& app, int argc, char** argv, const CLI::ParseError& error) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const auto commands = subcommand_names(app);
  if (args.empty() || args[0].starts_with("-"))
    return fmt::format("a command is required: {}", joined(commands));
  CLI::App* command = find_subcommand(app, args[0]);
  if (!command)
    return fmt::format("unknown command '{}'; commands are: {}{}", args[0], joined(commands),
                       nearest(args[0], commands));
  const auto items = subcommand_names(*command);
  const char* kind = args[0] == "run" ? "scene" : "problem";  // check's problems are scenes
  if (!items.empty()) {
    if (args.size() < 2 || args[1].starts_with("-"))
      return fmt::format("multigrain {}: a {} is required; {}s are: {}", args[0], kind, kind,
                         joined(items));
    CLI::App* item = find_subcommand(*command, args[1]);
    if (!item)
      return fmt::format("unknown {} '{}'; {}s are: {}{}", kind, args[1], kind, joined(items),
                         nearest(args[1], items));
    command = item;
  }
  std::vector<std::string> options;
  for (const CLI::Option* o : command->get_options()) options.push_back(o->get_name());
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (!args[i].starts_with("--")) continue;
    const std::string name = args[i].substr(0, args[i].find('='));
    if (!command->get_option_no_throw(name))
      return fmt::format("unknown option '{}' for 'multigrain {}'{} (see --help)", name,
                         command->get_parent() == &app
                             ? command->get_name()
                             : command->get_parent()->get_name() + " " + command->get_name(),
                         nearest(name, options));
  }
  return error.what();
}

/// `text` with every byte that is not printable UTF-8 written as \xNN: a message may quote a
/// value read from a corrupted file, and a terminal or a log must get text.
std::string printable(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = c < 0x80           ? 1
                         : (c >> 5) == 0x6  ? 2
                         : (c >> 4) == 0xe  ? 3
                         : (c >> 3) == 0x1e ? 4
                                            : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k)
      valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (length == 1 && c < 0x20 && c != '\n' && c != '\t') valid = false;
    if (length == 1 && c == 0x7f) valid = false;
    if (!valid) {
      out += fmt::format("\\x{:02x}", c);
      ++i;
      continue;
    }
    out.append(text, i, length);
    i += length;
  }
  return out;
}

/// An option given an empty value (`--out ""`) is refused, not taken as not given: every option
/// that takes a value, in every command.
void refuse_empty_values(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (o->get_type_size() != 0 && o->get_expected_min() > 0)
      o->check(CLI::Validator(
          [](std::string& value) {
            return value.empty() ? std::string("an empty value is not allowed") : std::string();
          },
          "", "non-empty"));
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    refuse_empty_values(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"multigrain: verification suite and benchmark harness for SPH dust-gas algorithms"};
  app.require_subcommand(1);
  const auto& build = multigrain::build_info();
  const auto share = multigrain::cli::installed_share_dir();
  app.set_version_flag(
      "--version",
      fmt::format("multigrain {}\ncommit {}\nbuild {}\ndata {}", build.version, build.commit,
                  build.flags, share.empty() ? "the source tree (not installed)" : share.string()));
  multigrain::cli::add_analytic_command(app);
  multigrain::cli::add_run_command(app);
  multigrain::cli::add_list_command(app);
  multigrain::cli::add_report_command(app);
  multigrain::cli::add_check_command(app);
  refuse_empty_values(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    fmt::print(stderr, "multigrain: error: {}\n", explain(app, argc, argv, e));
    return 2;
  } catch (const multigrain::ParameterError& e) {
    fmt::print(stderr, "multigrain: error: {}\n", printable(e.what()));
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "multigrain: error: out of memory: the run is too large for the memory this "
               "process may use (the machine's, or a limit such as ulimit -v)\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "multigrain: error: {}\n", printable(e.what()));
    return 1;
  }
  // What was printed must have reached its reader: a full disk or a closed stdout is a failure,
  // not a success with the JSON lost.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    fmt::print(stderr, "multigrain: error: cannot write to standard output ({})\n",
               std::strerror(errno));
    return 1;
  }
  return 0;
}

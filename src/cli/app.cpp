#include "app.hpp"

#include <charconv>
#include <filesystem>
#include <ostream>

#include "commands.hpp"
#include "plan_flags.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/core/version.hpp"
#include "standard_output.hpp"

namespace smplsynth::cli {

CLI::Option* add_threads_option(CLI::App& command, int& threads) {
  return command.add_option("--threads", threads, "threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
}

namespace {

// Passes a whole decimal int64 ≥ `least`; anything else is "must be WHAT, got TEXT", the value as
// given. from_chars, not CLI11's own conversion (strtoll), which takes a number past int64 as
// 9223372036854775807 and would have it reported as that.
CLI::Validator integer_at_least(std::int64_t least, const std::string& what,
                                const std::string& description) {
  return CLI::Validator(
      [least, what](std::string& text) -> std::string {
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error == std::errc() && end == text.data() + text.size() && value >= least) return "";
        return "must be " + what + ", got " + text;
      },
      description);
}

}  // namespace

CLI::Validator positive_count() {
  return integer_at_least(1, "a positive integer", "COUNT ≥ 1");
}

CLI::Validator row_index() {
  return integer_at_least(0, "an integer ≥ 0", "INDEX ≥ 0");
}

void fail_usage(std::string_view option, std::string_view message) {
  throw CLI::ValidationError(join_context(option, message));
}

void refuse_output_over_input(std::string_view option, const std::string& out,
                              std::initializer_list<std::string_view> inputs) {
  for (const std::string_view input : inputs) {
    std::error_code ignored;
    if (!input.empty() && std::filesystem::equivalent(out, input, ignored))
      fail(option, out + " is the input " + std::string(input) + "; choose another file");
  }
}

namespace {

// CLI11 reports a mistyped subcommand as an unexpected argument; name the one that was meant.
std::string suggestion(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> names;
  const CLI::App* scope = &app;
  std::size_t i = 0;
  // Walk down the subcommands that were typed correctly, then look at the next word.
  for (; i < args.size(); ++i) {
    const CLI::App* child = nullptr;
    for (const CLI::App* sub : scope->get_subcommands({})) {
      if (sub->get_name() == args[i]) child = sub;
    }
    if (child == nullptr) break;
    scope = child;
  }
  if (i == args.size() || args[i].starts_with("-")) return {};
  for (const CLI::App* sub : scope->get_subcommands({}))
    names.push_back(sub->get_name());
  const std::string suggestion = did_you_mean(args[i], names);
  return suggestion.empty() ? suggestion : " (" + suggestion + ")";
}

// The subcommands that ran: "smplsynth model info".
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* scope = &app;;) {
    const std::vector<CLI::App*> ran = scope->get_subcommands();
    if (ran.empty()) return path;
    scope = ran.front();
    path += " " + scope->get_name();
  }
}

// Parses `args` and runs the subcommand; its exit status.
int run_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"smplsynth: synthetic SMPL bodies for 3D pose transfer", "smplsynth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(generator_name()));
  Output output{out, err};

  CLI::App* model = app.add_subcommand("model", "Inspect and convert SMPL model files");
  model->require_subcommand(1);
  setup_model_info(*model, output);
  setup_model_convert(*model, output);
  setup_model_synth(*model, output);
  setup_model_random(*model, output);
  setup_forward(app, output);
  setup_generate(app, output);
  setup_verify(app, output);
  setup_manifest(app, output);
  CLI::App* bench = app.add_subcommand("bench", "Measure throughput");
  bench->require_subcommand(1);
  setup_bench_lbs(*bench, output);
  setup_bench_generate(*bench, output);
  setup_bench_transfer(*bench, output);
  setup_bench_render(*bench, output);
  setup_bench_skeleton(*bench, output);
  CLI::App* ranges =
      app.add_subcommand("ranges", "Pose-range tables: validate, compare, sample, clamp");
  ranges->require_subcommand(1);
  setup_ranges_validate(*ranges, output);
  setup_ranges_diff(*ranges, output);
  setup_ranges_sample(*ranges, output);
  setup_ranges_clamp(*ranges, output);
  setup_transfer(app, output);
  setup_check(app, output);
  CLI::App* weights =
      app.add_subcommand("weights", "NPT weights files: inspect, convert to smplsynth HDF5");
  weights->require_subcommand(1);
  setup_weights_info(*weights, output);
  setup_weights_convert(*weights, output);
  setup_render(app, output);
  setup_export(app, output);

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    err << "smplsynth: usage error: " << with_flags(e.what()) << suggestion(app, args) << "\n"
        << "Run 'smplsynth --help' for the commands and their options.\n";
    return kExitUsage;
  } catch (const Interrupted& e) {
    err << "smplsynth: error: " << with_flags(e.what()) << "\n";
    return kExitInterrupted;
  } catch (const Error& e) {
    err << "smplsynth: error: " << with_flags(e.what()) << "\n";
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    // Readers and makers name what they were doing (OutOfMemory, an Error, above); this is the
    // rest, named by its command.
    err << "smplsynth: error: out of memory in '" << command_path(app) << "'\n";
    return kExitFailure;
  }
  return kExitOk;
}

// A command's output counts only once it is written: a report lost to a full disk or /dev/full
// must not end in success. Flushes `out`; when that or an earlier write failed, says why and
// turns success into failure (a failed command keeps its own status).
int deliver_output(int status, std::ostream& out, std::ostream& err) {
  out.flush();
  if (!out.fail()) return status;
  err << "smplsynth: error: write error: " << write_failure(out) << "\n";
  return status == kExitOk ? kExitFailure : status;
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return deliver_output(run_command(args, out, err), out, err);
}

}  // namespace smplsynth::cli

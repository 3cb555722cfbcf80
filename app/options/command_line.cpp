#include "app/options/command_line.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

namespace blendmap::app::options {

namespace {

constexpr size_t kHelpColumn = 30, kHelpWidth = 118;

// Breaks `text` into lines of at most `width` characters at spaces (CLI11 2.1 does not wrap; it indents what follows
// a newline).
std::string wrap(const std::string& text, size_t width) {
  std::string out, line;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  return out + line;
}

// The help as the programs printed it before CLI11: the synopsis first, then the description and the options.
class SynopsisFormatter : public CLI::Formatter {
 public:
  explicit SynopsisFormatter(std::string synopsis) : synopsis_(std::move(synopsis)) { column_width(kHelpColumn); }
  std::string make_usage(const CLI::App*, std::string) const override { return ""; }
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap(opt->get_description(), kHelpWidth - kHelpColumn);
  }
  std::string make_description(const CLI::App* app) const override {
    std::string out = "usage: " + synopsis_ + "\n";
    if (!app->get_description().empty()) out += "\n" + app->get_description() + "\n";
    return out;
  }

 private:
  std::string synopsis_;
};

std::string seeHelp(const CLI::App& app) {
  return "see " + app.get_name() + " --help";
}

// CLI11 reports a rejected value as "--ks: <validator message>"; the validators (option_spec.cpp) say "must be ...",
// so the two read as one sentence: "--ks must be a number in [0, 1000000] (got '0x10')".
std::string sentence(const std::string& what) {
  const size_t colon = what.find(": ");
  if (colon != std::string::npos && what.rfind("-", 0) == 0 && what.compare(colon + 2, 5, "must ") == 0)
    return what.substr(0, colon) + " " + what.substr(colon + 2);
  return what;
}

std::string unknownOption(const CLI::App& app, const std::string& arg) {
  if (arg.rfind("-", 0) != 0 || arg.size() < 2)
    return app.get_name() + ": unexpected argument '" + arg + "' (options start with --; " + seeHelp(app) + ")";
  std::string name = arg.substr(arg.find_first_not_of('-'));
  name = name.substr(0, name.find('='));
  std::string hint;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames())
      if (!name.empty() && (l.find(name) != std::string::npos || name.find(l) != std::string::npos)) hint = l;
  }
  return app.get_name() + ": unknown option --" + name + (hint.empty() ? "" : " (did you mean --" + hint + "?)") +
         "; " + seeHelp(app);
}

}  // namespace

void setSynopsis(CLI::App& app, const std::string& synopsis) {
  app.formatter(std::make_shared<SynopsisFormatter>(synopsis));
}

std::vector<std::string> argsFrom(int argc, char** argv, int first) {
  std::vector<std::string> args;
  for (int i = first; i < argc; ++i) args.emplace_back(argv[i]);
  return args;
}

bool parseCommandLine(CLI::App& app, const std::vector<std::string>& args) {
  app.allow_extras();  // unknown arguments are reported below, with a hint, instead of CLI11's generic message
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes a vector from its back
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return false;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return false;
  } catch (const CLI::ArgumentMismatch& e) {
    // "--ks: 1 required TEXT missing": the option ended the line or was followed by another option.
    const std::string what = e.what(), name = what.substr(0, what.find(':'));
    const CLI::Option* opt = app.get_option_no_throw(name);
    if (!opt) throw UsageError(app.get_name() + ": " + what);
    throw UsageError(app.get_name() + ": " + name + " needs a value (" + opt->get_option_text() + "); " + seeHelp(app));
  } catch (const CLI::ParseError& e) {
    throw UsageError(app.get_name() + ": " + sentence(e.what()));
  }
  const std::vector<std::string> extras = app.remaining();
  if (!extras.empty()) throw UsageError(unknownOption(app, extras.front()));
  return true;
}

void require(const CLI::App& app, const std::string& name) {
  const CLI::Option* opt = app.get_option_no_throw("--" + name);
  if (!opt || opt->count() == 0 || opt->as<std::string>().empty())
    throw UsageError(app.get_name() + ": missing --" + name + "; " + seeHelp(app));
}

}  // namespace blendmap::app::options

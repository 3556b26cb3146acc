#include "cases/driver/cli.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

namespace lbstall::cli {

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  double x = 0;
  const auto r = std::from_chars(s.data(), end, x);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(x)) return false;
  v = x;
  return true;
}

bool parse_int(const std::string& s, int& v) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  int x = 0;
  const auto r = std::from_chars(s.data(), end, x);
  if (r.ec != std::errc() || r.ptr != end) return false;
  v = x;
  return true;
}

namespace {

// Shortest text that reads back to the same double (0.1 -> "0.1").
std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// An option's value the option's own parser refused; thrown from CLI11's callbacks and
// turned into Parser::fail's line.
struct FlagError {
  std::string flag, reason;
};

// --help as lbstall has always printed it: "  --name VALUE   help [default: X]", one line
// per flag (tests/fuzz_flags.py reads the flags from it), grouped by concern.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    return opt->get_expected_max() == 0 ? "" : " VALUE";
  }
  // One blank line between groups: CLI11 puts one before each group and one after, so the
  // groups lose theirs before and the usage line gets it.
  std::string make_group(std::string group, bool is_positional, std::vector<const CLI::Option*> opts) const override {
    std::string text = CLI::Formatter::make_group(std::move(group), is_positional, std::move(opts));
    return text.rfind('\n', 0) == 0 ? text.substr(1) : text;
  }
  std::string make_usage(const CLI::App* app, std::string name) const override {
    return CLI::Formatter::make_usage(app, std::move(name)) + "\n";
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    if (opt->get_expected_max() == 0) return opt->get_description();
    return opt->get_description() + " [default: " + opt->get_default_str() + "]";
  }
};

// A text value a config file cannot hold: CLI11's reader cuts a line at '#' and does not
// unescape quotes.
bool writable_as_toml(const std::string& text) {
  return text.find_first_of("\"#\n\r") == std::string::npos;
}

}  // namespace

Parser::Parser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void Parser::group(std::string heading) { group_ = std::move(heading); }

void Parser::add(Option o) {
  o.group = group_;
  o.default_text = o.get();
  options_.push_back(std::move(o));
}

void Parser::option(const std::string& name, double& value, const std::string& help) {
  add({.name = name,
       .help = help,
       .set = [&value](const std::string& s) { return parse_double(s, value); },
       .get = [&value] { return format_double(value); }});
}

void Parser::option(const std::string& name, int& value, const std::string& help) {
  add({.name = name,
       .help = help,
       .set = [&value](const std::string& s) { return parse_int(s, value); },
       .get = [&value] { return std::to_string(value); }});
}

void Parser::option(const std::string& name, std::string& value, const std::string& help) {
  add({.name = name,
       .help = help,
       .is_text = true,
       .set =
           [&value](const std::string& s) {
             value = s;
             return true;
           },
       .get = [&value] { return value; }});
}

void Parser::flag(const std::string& name, bool& value, const std::string& help) {
  add({.name = name,
       .help = help,
       .is_switch = true,
       .switch_value = &value,
       .set = [](const std::string&) { return true; },
       .get = [&value] { return std::string(value ? "true" : "false"); }});
}

// --help's groups from the grid to the run: options of a group the list does not name
// come last; within a group, in the order the case registered them.
std::vector<std::size_t> Parser::in_help_order() const {
  static const std::vector<std::string> order = {"Resolution", "Flow",   "Numerics", "Motion",
                                                 "Control",    "Sensors", "Output",   "Run"};
  auto rank = [](const std::string& group) {
    return std::find(order.begin(), order.end(), group) - order.begin();
  };
  std::vector<std::size_t> index(options_.size());
  for (std::size_t k = 0; k < index.size(); ++k) index[k] = k;
  std::stable_sort(index.begin(), index.end(),
                   [&](std::size_t a, std::size_t b) { return rank(options_[a].group) < rank(options_[b].group); });
  return index;
}

const Parser::Option* Parser::find(const std::string& name) const {
  for (const auto& o : options_)
    if (o.name == name) return &o;
  return nullptr;
}

bool Parser::is_text(const std::string& name) const {
  const Option* o = find(name);
  return o && o->is_text;
}

void Parser::fail_from(const std::exception& e, const std::string& fallback) const {
  fail_naming_flag(e.what(), fallback);
}

void Parser::fail_naming_flag(const std::string& what, const std::string& fallback) const {
  const auto colon = what.find(": ");
  if (what.rfind("--", 0) == 0 && colon != std::string::npos) fail(what.substr(0, colon), what.substr(colon + 2));
  fail(fallback, what);
}

void Parser::fail(const std::string& name, const std::string& reason) const {
  std::cerr << program_ << ": " << name << ": " << reason << " (see --help)\n";
  std::exit(2);
}

void Parser::warn(const std::string& name, const std::string& reason) const {
  std::cerr << program_ << ": " << name << ": warning: " << reason << "\n";
}

// The rules lbstall's command lines keep that CLI11 alone does not: no positional
// arguments, a value flag takes the next argument unless it looks like a flag (so that a
// forgotten value is not silently the next flag's name), a switch takes no value but
// "=true" or "=false", "--" is not an end-of-flags marker, one --config. Records which
// flags the command line gives (they win over the config file's) and hands CLI11 the
// arguments as "--name", "value" pairs (so that "--name=" is an empty value, not a
// request for the next argument).
void Parser::check_arguments(int argc, const char* const* argv) {
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--help" || arg == "-h") {
      tokens_.push_back(arg);
      continue;
    }
    if (arg.rfind("--", 0) != 0) fail(arg, "unexpected argument (flags are --name VALUE)");
    std::string key = arg.substr(2), value;
    const auto eq = key.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    }
    const Option* o = find(key);
    if (!o && key != "config" && key != "write-config") fail("--" + key, "unknown flag");
    given_.push_back(key);
    if (o && o->is_switch) {
      if (inline_value && value != "true" && value != "false")
        fail("--" + key, "is a switch: no value, or =true / =false");
      tokens_.push_back(inline_value ? arg : "--" + key);
      continue;
    }
    double number;
    if (!inline_value) {
      if (a + 1 >= argc || (std::string(argv[a + 1]).rfind("--", 0) == 0 && !parse_double(argv[a + 1], number)))
        fail("--" + key, "missing value");
      value = argv[++a];
    }
    if (key == "write-config" && value.empty()) fail("--write-config", "must not be empty");
    if (key == "config") {
      if (std::count(given_.begin(), given_.end(), "config") > 1) fail("--config", "given twice (one file per run)");
      config_file_ = value;
    }
    tokens_.push_back("--" + key);
    tokens_.push_back(value);
  }
}

// What CLI11's reader lets pass or reads otherwise than it looks: a key given twice (CLI11
// keeps the first of two lines apart), a '#' inside a quoted value (CLI11 cuts the line
// there), a switch whose value is not true or false (CLI11 takes yes, on, 1.5, ...), and
// an unquoted list for a text option (CLI11 reads an array).
void Parser::check_config_file() const {
  std::ifstream in(config_file_);
  if (!in) return;  // CLI11 says it cannot read it
  std::vector<std::pair<std::string, int>> seen;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#' || line[first] == ';' || line[first] == '[') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;  // CLI11 names it an unknown key
    auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t\r"), e = t.find_last_not_of(" \t\r");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    const std::string key = trim(line.substr(0, eq));
    std::string value = trim(line.substr(eq + 1));
    if (!value.empty() && value.front() != '"') value = trim(value.substr(0, value.find('#')));  // "x = 1  # why"
    const std::string where = " (in " + config_file_ + ", line " + std::to_string(number) + ")";
    for (const auto& [name, at] : seen)
      if (name == key)
        fail("--config", "key '" + key + "' given twice in " + config_file_ + " (lines " + std::to_string(at) +
                             " and " + std::to_string(number) + ")");
    seen.emplace_back(key, number);
    const Option* o = find(key);
    if (!o) continue;  // CLI11 names an unknown key
    if (!value.empty() && value.front() == '"' && value.find('#') < value.find('"', 1))
      fail("--" + key, "a '#' inside a value, which a config file cannot hold" + where);
    if (o->is_switch && value != "true" && value != "false")
      fail("--" + key, "cannot parse '" + value + "'" + where + "; true or false");
    if (o->is_text && !value.empty() && value.front() != '"' && value.find(',') != std::string::npos)
      fail("--" + key, "a list must be quoted: " + key + " = \"" + value + "\"" + where);
  }
}

void Parser::parse_with_cli11() {
  CLI::App app(summary_ + "\n", program_);
  auto formatter = std::make_shared<HelpFormatter>();
  std::size_t width = 0;
  for (const auto& o : options_) width = std::max(width, o.name.size() + (o.is_switch ? 0 : 6));
  formatter->column_width(std::max<std::size_t>(width + 6, 30));  // "  --" + name + two blanks
  app.formatter(formatter);
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_help_flag();  // added last, below, so that the groups come in registration order

  for (const std::size_t k : in_help_order()) {
    Option& o = options_[k];
    if (o.is_switch) {
      app.add_flag("--" + o.name, *o.switch_value, o.help)->group(o.group);
      continue;
    }
    const bool from_command_line = std::count(given_.begin(), given_.end(), o.name) > 0;
    auto apply = [this, &o, from_command_line](const CLI::results_t& results) {
      const std::string where = from_command_line ? "" : " (in " + config_file_ + ")";
      if (!from_command_line && results.size() != 1)
        throw FlagError{"--" + o.name, "takes one value, the config file gives " + std::to_string(results.size()) +
                                           " (an array)" + where};
      for (const auto& text : results)  // repeated on the command line: each must parse, the last wins
        if (!o.set(text)) throw FlagError{"--" + o.name, "cannot parse '" + text + "'" + where};
      return true;
    };
    app.add_option("--" + o.name, CLI::callback_t(apply), o.help)
        ->default_str(o.default_text)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->group(o.group);
  }
  app.set_config("--config", "", "read options from this TOML file (name = value; the command line wins)")
      ->group("Run");
  app.add_option("--write-config", write_config_file_,
                 "write every option of this run as TOML to this file and exit (a --config file that repeats it)")
      ->configurable(false)
      ->group("Run");
  app.set_help_flag("-h,--help", "this text")->group("Run");

  try {
    std::vector<std::string> reversed(tokens_.rbegin(), tokens_.rend());  // CLI11 reads from the back
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    std::exit(0);
  } catch (const FlagError& e) {
    fail(e.flag, e.reason);
  } catch (const CLI::ParseError& e) {
    fail_from_cli11(e);
  }
}

// CLI11's own refusals, as "--flag: reason" (config files mostly: the pre-scan and the
// options' parsers catch the command line's).
void Parser::fail_from_cli11(const CLI::ParseError& error) const {
  const std::string what = error.what(), in_file = " (" + config_file_ + ")";
  if (dynamic_cast<const CLI::FileError*>(&error)) fail("--config", "cannot read '" + config_file_ + "'");
  if (dynamic_cast<const CLI::ConfigError*>(&error)) {
    // CLI11's texts: "INI was not able to parse KEY" (KEY.++ for a [section] line), "KEY:
    // This option is not allowed in a configuration file".
    const std::string unknown = "INI was not able to parse ", section_mark = ".++", not_here = ": This option";
    if (what.rfind(unknown, 0) == 0) {
      const std::string key = what.substr(unknown.size());
      if (key.size() > section_mark.size() && key.compare(key.size() - section_mark.size(), section_mark.size(),
                                                          section_mark) == 0)
        fail("--config", "unknown section [" + key.substr(0, key.size() - section_mark.size()) + "] in " +
                             config_file_);
      std::string dashed = key;
      std::replace(dashed.begin(), dashed.end(), '_', '-');
      const std::string hint = dashed != key && find(dashed) ? " (keys are the flags' names: '" + dashed + "')" : "";
      fail("--config", "unknown key '" + key + "' in " + config_file_ + hint);
    }
    if (const auto at = what.find(not_here); at != std::string::npos)
      fail("--config", "'" + what.substr(0, at) + "' cannot be set in a config file" + in_file);
    fail("--config", what + in_file);
  }
  if (dynamic_cast<const CLI::ConversionError*>(&error)) {
    // A switch's value in the config file that is not a truth value: "Could not convert:
    // --name = VALUE".
    const std::string head = "Could not convert: ";
    const auto eq = what.find(" = ");
    if (what.rfind(head + "--", 0) == 0 && eq != std::string::npos)
      fail(what.substr(head.size(), eq - head.size()),
           "cannot parse '" + what.substr(eq + 3) + "' (in " + config_file_ + "; true or false)");
  }
  // Whatever else CLI11 refuses names its option first ("--name: ..."), or is the file's.
  fail_naming_flag(what, config_file_.empty() ? "--help" : "--config");
}

void Parser::parse(int argc, const char* const* argv) {
  check_arguments(argc, argv);
  if (!config_file_.empty()) check_config_file();
  parse_with_cli11();
  // The options as given (with the defaults of the rest): the case's checks may fill in
  // derived values (the checkpoint beside --out, say), which a config file should leave
  // derived.
  for (const auto& o : options_) parsed_values_.push_back(o.get());
}

Parser::ConfigText Parser::config_text() const {
  ConfigText out;
  out.text = "# " + program_ + ": every option of a run; `" + program_ +
             " --config FILE` repeats it (flags given beside --config win over this file).\n";
  std::string group;
  for (const std::size_t k : in_help_order()) {
    const Option& o = options_[k];
    if (o.group != group) {
      group = o.group;
      out.text += "\n# " + group + "\n";
    }
    const std::string value = k < parsed_values_.size() ? parsed_values_[k] : o.get();
    if (o.is_text && !writable_as_toml(value) && out.problem.empty())
      out.problem = "--" + o.name + "'s value '" + value + "' holds a '\"' or '#', which a config file cannot";
    out.text += o.name + " = " + (o.is_text ? "\"" + value + "\"" : value) + "\n";
  }
  return out;
}

void Parser::write_config_if_asked() const {
  if (write_config_file_.empty()) return;
  const ConfigText config = config_text();
  if (!config.problem.empty()) fail("--write-config", config.problem);
  std::ofstream file(write_config_file_);
  file << config.text;
  file.close();
  if (!file) fail("--write-config", "cannot write '" + write_config_file_ + "'");
  std::exit(0);
}

std::vector<std::pair<std::string, std::string>> Parser::values() const {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& o : options_) v.emplace_back(o.name, o.get());
  return v;
}

}  // namespace lbstall::cli

// This header: the command line and config files of every case binary, on CLI11 (Debian's
// libcli11-dev). Every flag is "--name VALUE" (or a bare switch), has a default, a help
// line and a group of --help (resolution, motion, control, output, run). Every option can
// also come from a TOML file (--config FILE: "name = value" lines; the command line wins
// over the file), and --write-config FILE writes every effective option in that form, so
// that `BINARY --config FILE` repeats a run. An unknown flag or key, a missing or malformed
// value, or a value the case rejects is one line on stderr naming the flag, and exit code
// 2, before any work.
#pragma once

#include <deque>
#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class ParseError;
}

namespace lbstall::cli {

class Parser {
 public:
  Parser(std::string program, std::string summary);

  // The options registered after this call are listed under `heading` in --help.
  void group(std::string heading);

  void option(const std::string& name, double& value, const std::string& help);
  void option(const std::string& name, int& value, const std::string& help);
  void option(const std::string& name, std::string& value, const std::string& help);
  void flag(const std::string& name, bool& value, const std::string& help);

  // Parses argv (and the --config file); prints the help and exits 0 on --help; exits 2
  // on any error.
  void parse(int argc, const char* const* argv);

  // --write-config FILE: writes every option's current value (values()) as TOML to FILE
  // and exits 0. Called where the case's checks have all passed and before any output.
  void write_config_if_asked() const;

  // "--name: reason" on stderr, exit code 2.
  [[noreturn]] void fail(const std::string& name, const std::string& reason) const;
  // "--name: warning: reason" on stderr, and the run goes on.
  void warn(const std::string& name, const std::string& reason) const;
  // The same for an error of the libraries whose message starts with the flag to blame,
  // "--name: reason" (boundary/, control/ and the case helpers throw those); any other
  // message is blamed on `fallback`.
  [[noreturn]] void fail_from(const std::exception& e, const std::string& fallback) const;

  // Every option's name and current value as text, for the run file's attributes and
  // --write-config (the same set, in registration order).
  std::vector<std::pair<std::string, std::string>> values() const;

  // True for a text option (--naca 0012 is text, not the number 12).
  bool is_text(const std::string& name) const;

  // The TOML text --write-config writes: every option as parse() left it (the command
  // line and the config file over the defaults); `problem` names a text value a config
  // file cannot hold ('"' or '#'), empty if none.
  struct ConfigText {
    std::string text, problem;
  };
  ConfigText config_text() const;

 private:
  struct Option {
    std::string name{}, help{}, group{}, default_text{};  // group, default_text: set by add()
    bool is_switch = false, is_text = false;
    bool* switch_value = nullptr;
    std::function<bool(const std::string&)> set{};  // false if the text does not parse
    std::function<std::string()> get{};
  };
  void add(Option o);
  const Option* find(const std::string& name) const;
  std::vector<std::size_t> in_help_order() const;
  void check_arguments(int argc, const char* const* argv);
  void check_config_file() const;
  void parse_with_cli11();
  [[noreturn]] void fail_naming_flag(const std::string& what, const std::string& fallback) const;
  [[noreturn]] void fail_from_cli11(const CLI::ParseError& error) const;

  std::string program_, summary_, group_ = "Options";
  std::deque<Option> options_;  // a deque: CLI11's callbacks keep references to its elements
  std::vector<std::string> given_;   // flags given on the command line
  std::vector<std::string> tokens_;  // the command line as "--name", "value" pairs, for CLI11
  std::string config_file_, write_config_file_;
  std::vector<std::string> parsed_values_;  // every option's text right after parse()
};

// Strict parsers: the whole string must be a finite number / an integer in range.
bool parse_double(const std::string& s, double& v);
bool parse_int(const std::string& s, int& v);

}  // namespace lbstall::cli

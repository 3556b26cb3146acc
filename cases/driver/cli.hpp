// This header: a small flag parser. Every flag is "--name VALUE" (or a bare switch), has a
// default and a help line; an unknown flag, a missing or malformed value, or a value the
// case rejects is one line on stderr naming the flag, and exit code 2, before any work.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace lbstall::cli {

class Parser {
 public:
  Parser(std::string program, std::string summary);

  void option(const std::string& name, double& value, const std::string& help);
  void option(const std::string& name, int& value, const std::string& help);
  void option(const std::string& name, std::string& value, const std::string& help);
  void flag(const std::string& name, bool& value, const std::string& help);

  // Parses argv; prints the help and exits 0 on --help; exits 2 on any error.
  void parse(int argc, const char* const* argv);

  // "--name: reason" on stderr, exit code 2.
  [[noreturn]] void fail(const std::string& name, const std::string& reason) const;
  // "--name: warning: reason" on stderr, and the run goes on.
  void warn(const std::string& name, const std::string& reason) const;
  // The same for an error of the libraries whose message starts with the flag to blame,
  // "--name: reason" (boundary/, control/ and the case helpers throw those); any other
  // message is blamed on `fallback`.
  [[noreturn]] void fail_from(const std::exception& e, const std::string& fallback) const;

  // Every option's name and current value as text, for the run file's attributes.
  std::vector<std::pair<std::string, std::string>> values() const;

 private:
  struct Option {
    std::string name, help, default_text;
    bool is_switch;
    std::function<bool(const std::string&)> set;  // false if the text does not parse
    std::function<std::string()> get;
  };
  void add(Option o);
  void print_help() const;

  std::string program_, summary_;
  std::vector<Option> options_;
};

// Strict parsers: the whole string must be a finite number / an integer in range.
bool parse_double(const std::string& s, double& v);
bool parse_int(const std::string& s, int& v);

}  // namespace lbstall::cli

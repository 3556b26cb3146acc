#include "cases/driver/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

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
}  // namespace

Parser::Parser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void Parser::add(Option o) {
  o.default_text = o.get();
  options_.push_back(std::move(o));
}

void Parser::option(const std::string& name, double& value, const std::string& help) {
  add({name, help, "", false, [&value](const std::string& s) { return parse_double(s, value); },
       [&value] { return format_double(value); }});
}

void Parser::option(const std::string& name, int& value, const std::string& help) {
  add({name, help, "", false, [&value](const std::string& s) { return parse_int(s, value); },
       [&value] { return std::to_string(value); }});
}

void Parser::option(const std::string& name, std::string& value, const std::string& help) {
  add({name, help, "", false,
       [&value](const std::string& s) {
         value = s;
         return true;
       },
       [&value] { return value; }});
}

void Parser::flag(const std::string& name, bool& value, const std::string& help) {
  add({name, help, "", true,
       [&value](const std::string&) {
         value = true;
         return true;
       },
       [&value] { return std::string(value ? "true" : "false"); }});
}

void Parser::fail_from(const std::exception& e, const std::string& fallback) const {
  const std::string what = e.what();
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

void Parser::print_help() const {
  std::cout << "usage: " << program_ << " [options]\n\n" << summary_ << "\n\noptions:\n";
  std::cout << "  --help                 this text\n";
  for (const auto& o : options_) {
    std::string head = "  --" + o.name + (o.is_switch ? "" : " VALUE");
    if (head.size() < 24) head.resize(24, ' ');
    std::cout << head << " " << o.help;
    if (!o.is_switch) std::cout << " [default: " << o.default_text << "]";
    std::cout << "\n";
  }
}

void Parser::parse(int argc, const char* const* argv) {
  for (int a = 1; a < argc; ++a) {
    std::string arg = argv[a];
    if (arg == "--help" || arg == "-h") {
      print_help();
      std::exit(0);
    }
    if (arg.rfind("--", 0) != 0) fail(arg, "unexpected argument (flags are --name VALUE)");
    std::string key = arg.substr(2), text;
    bool inline_value = false;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      text = key.substr(eq + 1);
      key = key.substr(0, eq);
      inline_value = true;
    }
    Option* found = nullptr;
    for (auto& o : options_)
      if (o.name == key) found = &o;
    if (!found) fail("--" + key, "unknown flag");
    if (found->is_switch) {
      if (inline_value) fail("--" + key, "is a switch and takes no value");
      found->set("");
      continue;
    }
    if (!inline_value) {
      double number;
      if (a + 1 >= argc || (std::string(argv[a + 1]).rfind("--", 0) == 0 && !parse_double(argv[a + 1], number)))
        fail("--" + key, "missing value");
      text = argv[++a];
    }
    if (!found->set(text)) fail("--" + key, "cannot parse '" + text + "'");
  }
}

std::vector<std::pair<std::string, std::string>> Parser::values() const {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& o : options_) v.emplace_back(o.name, o.get());
  return v;
}

}  // namespace lbstall::cli

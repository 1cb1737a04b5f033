#pragma once
// Independent readers written in Python (tests/tools/*.py, run with Debian's /usr/bin/python3
// and its packages: ezdxf for DXF): run one on a file and parse the JSON it prints.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace holdfast_test {

inline const char* const kPython = "/usr/bin/python3";

// Quotes a word for /bin/sh.
inline std::string ShellQuoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return q + "'";
}

// Why Debian's Python cannot import `module`, or empty when it can.
inline std::string MissingPythonModule(const std::string& module) {
  if (!std::filesystem::exists(kPython)) {
    return std::string(kPython) + " is not installed";
  }
  const std::string command =
      std::string(kPython) + " -c " + ShellQuoted("import " + module) + " > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) {
    return "python module '" + module + "' is not installed (scripts/setup.sh installs it)";
  }
  return {};
}

// Runs `script` (a path) with `args` and parses its standard output as JSON; a failure to run
// or to parse is a test failure (std::nullopt), with the script's output in the message.
inline std::optional<nlohmann::json> RunPythonReader(const std::filesystem::path& script,
                                                     const std::vector<std::string>& args) {
  std::string command = std::string(kPython) + " " + ShellQuoted(script.string());
  for (const std::string& a : args) {
    command += ' ';
    command += ShellQuoted(a);
  }
  command += " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) {
    ADD_FAILURE() << "cannot run " << command;
    return std::nullopt;
  }
  std::string out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) {
    out.append(buffer.data(), n);
  }
  const int status = pclose(pipe.release());
  if (status != 0) {
    ADD_FAILURE() << command << " failed (" << status << "):\n" << out;
    return std::nullopt;
  }
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << command << " printed no JSON (" << e.what() << "):\n" << out.substr(0, 2000);
    return std::nullopt;
  }
}

}  // namespace holdfast_test

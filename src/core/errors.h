// Typed exceptions raised at the boundary (loaders, option parsing, writers). Inside the library
// invariants are asserts. The CLI maps InputError and OptionError to exit code 2, the rest to 1.
#pragma once

#include <stdexcept>
#include <string>

namespace autocage {

/// Base of every error autocage raises on purpose. what() is one line, without "error: ".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file or mesh that cannot be used: "FILE: what is wrong (line N)".
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& problem, long line = 0)
      : Error(format(file, problem, line)), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

  static std::string format(const std::string& file, const std::string& problem, long line) {
    std::string s = file.empty() ? problem : file + ": " + problem;
    if (line > 0) s += " (line " + std::to_string(line) + ")";
    return s;
  }

 private:
  std::string file_;
  long line_ = 0;
};

/// A parameter out of range or malformed: the message says what is allowed.
class OptionError : public Error {
 public:
  using Error::Error;
};

/// Reading or writing failed for a reason other than the content (permissions, disk, missing folder).
class IoError : public Error {
 public:
  IoError(const std::string& file, const std::string& problem) : Error(file + ": " + problem) {}
};

}  // namespace autocage

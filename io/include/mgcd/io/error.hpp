#pragma once
/// The one exception type of mgcd::io (STYLE habit 10: config and I/O may throw; the apps catch
/// it at their boundary and turn it into a one-line message and an exit code).

#include <stdexcept>
#include <string>

namespace mgcd::io {

/// A file could not be read or written, or its contents are malformed. what() is one line that
/// names the file and, where one applies, the line number and the offending field or value.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mgcd::io

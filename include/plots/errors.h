// The exceptions plots raises at its boundaries. Every error a user can cause
// (a bad file, a bad flag, a misbehaving user environment) arrives as one of
// these, with a message naming what is wrong and where; the library never
// calls exit(), and the command-line tools map these types to exit codes.
#pragma once

#include <stdexcept>
#include <string>

#include "plots/export.h"

namespace plots {

// Base of every plots exception.
class PLOTS_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input from outside the program: a demonstration or data file that is
// malformed, a demonstration that does not fit its environment, an unknown
// name. The message names the file, the field and the position.
class PLOTS_API InputError : public Error {
 public:
  using Error::Error;
};

// An action index outside [0, num_actions) was given to an environment.
class PLOTS_API ActionOutOfRange : public Error {
 public:
  using Error::Error;
};

// An environment broke its contract, e.g. it is not deterministic: replaying
// a plan that matched before no longer matches.
class PLOTS_API EnvironmentContractError : public Error {
 public:
  using Error::Error;
};

// `text` as the library's messages show a name or value that came from a
// file or the command line: in single quotes, with control characters
// (escape sequences, NUL) written as JSON escapes (\u001b), quotes and
// backslashes escaped and invalid UTF-8 replaced, so such a string can
// neither drive the terminal nor cut the message short. For the messages
// of a tool, a plugin or a user's environment to quote as plots does.
PLOTS_API std::string quoted(const std::string& text);

}  // namespace plots

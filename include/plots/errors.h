// The exceptions plots raises at its boundaries. Every error a user can cause
// (a bad file, a bad flag, a misbehaving user environment) arrives as one of
// these, with a message naming what is wrong and where; the library never
// calls exit(), and the command-line tools map these types to exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace plots {

// Base of every plots exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input from outside the program: a demonstration or data file that is
// malformed, a demonstration that does not fit its environment, an unknown
// name. The message names the file, the field and the position.
class InputError : public Error {
 public:
  using Error::Error;
};

// An action index outside [0, num_actions) was given to an environment.
class ActionOutOfRange : public Error {
 public:
  using Error::Error;
};

// An environment broke its contract, e.g. it is not deterministic: replaying
// a plan that matched before no longer matches.
class EnvironmentContractError : public Error {
 public:
  using Error::Error;
};

}  // namespace plots

// Error types. Every library throws its own kind of InputError for bad input from a user (the command
// line maps them all to exit code 2, naming the place); anything else is internal (exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace ef {

// A problem with the user's input. The message is complete and user-facing, e.g.
// "scenarios/a.yaml:12:5: demand[1].density: unknown key 'densty'".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A scenario file (or a Moving AI map or .scen file) that is malformed or breaks a rule of the format.
class ScenarioError : public InputError {
 public:
  using InputError::InputError;
};

// A planning query that cannot be asked: a point outside the domain, in a blocked cell, not finite.
class PlanningError : public InputError {
 public:
  using InputError::InputError;
};

// A vehicle model that is unknown or has unusable parameters.
class ModelError : public InputError {
 public:
  using InputError::InputError;
};

// A request to a running mission that cannot be met (an event it cannot take, an unknown vehicle).
class MissionError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace ef

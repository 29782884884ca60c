#pragma once
//! msp's exception hierarchy. Every message names the file (where there is one), the element
//! and the problem; the CLI maps each type to a documented exit code (see README, "Exit codes").
#include <stdexcept>
#include <string>

namespace msp {

//! Base class of every error msp throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A file cannot be opened, parsed or written (missing, empty, truncated, garbage, bad indices).
class IOError : public Error {
 public:
  using Error::Error;
};

//! The input is readable but unusable for the requested operation: mesh defects, bad options,
//! targets that violate Gauss-Bonnet.
class InvalidInput : public Error {
 public:
  using Error::Error;
};

//! A numerical method failed to reach its tolerance (it says how far it got).
class SolverError : public Error {
 public:
  using Error::Error;
};

}  // namespace msp

#pragma once
/// \file errors.h
/// The exceptions lapdeform throws. Every message starts with the function or file it concerns
/// and says what is wrong, so a driver can print it as one line.

#include <stdexcept>
#include <string>

namespace lapdeform {

/// Base of every lapdeform exception.
class Error : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

/// A violated precondition: bad mesh, empty or overlapping selections, unconstrained components.
class InvalidInput : public Error
{
  public:
    using Error::Error;
};

/// A file that cannot be read, parsed or written.
class IoError : public Error
{
  public:
    using Error::Error;
};

/// A factorisation or solve that did not succeed (`info() != Success`, or a non-finite result).
class SolverError : public Error
{
  public:
    using Error::Error;
};

}  // namespace lapdeform

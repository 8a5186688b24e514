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
    /// \param column the unknown (row and column of the original matrix, before any ordering)
    ///        where a Cholesky factorisation met a non-positive pivot; −1 when not known
    explicit SolverError(const std::string& what, long column = -1)
        : Error(what), column_(column)
    {
    }

    /// \return the unknown where positive definiteness failed, or −1.
    long column() const { return column_; }

  private:
    long column_;
};

}  // namespace lapdeform

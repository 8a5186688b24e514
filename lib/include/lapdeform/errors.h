#pragma once
/// \file errors.h
/// The exceptions lapdeform throws. Every message starts with the function or file it concerns
/// and says what is wrong, so a driver can print it as one line.

#include <stdexcept>
#include <string>
#include <utility>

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

/// An options struct with a field outside its domain, e.g. `DeformationOptions::handle_weight`
/// out of [1e-8, 1e8]: what() is "STRUCT::FIELD: REASON", `field()` names the field as a path
/// ("handle_weight", "laplacian.degenerate_tolerance"), so a front end can name its own
/// spelling of the option.
class InvalidOption : public InvalidInput
{
  public:
    InvalidOption(const std::string& structure, std::string field, std::string reason)
        : InvalidInput(structure + "::" + field + ": " + reason), field_(std::move(field)),
          reason_(std::move(reason))
    {
    }

    /// \return the field's path inside the struct the check was made on.
    const std::string& field() const { return field_; }
    /// \return what is wrong with its value, without the field's name.
    const std::string& reason() const { return reason_; }

  private:
    std::string field_;
    std::string reason_;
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

#pragma once
/// \file errors.h
/// The exceptions lapdeform throws. Every message names what the user gave (the file and line,
/// the option, the vertex, the selection) and says what is wrong, never the function that found
/// it: messages reach users as the driver's one-line errors and Python's exceptions, where a
/// function name is noise and a file or option name is what they can act on. Text that comes
/// from the user or a file is put in a message through `printable` or `quote`, so that every
/// message stays one line.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lapdeform {

/// `text` as a message shows it on one line: a newline, carriage return and tab become `\n`,
/// `\r`, `\t`, another control byte (below 0x20, and 0x7f) or a byte that is not part of
/// valid UTF-8 becomes `\xNN`; valid UTF-8 is kept, but for the C1 controls (U+0080 to U+009F)
/// and the line and paragraph separators (U+2028, U+2029), which become `\uNNNN` because some
/// readers break lines there too. Text longer than `max_bytes` is cut at a
/// character boundary and ends in "…". A backslash is kept as it is, so that a path reads as
/// typed.
std::string printable(std::string_view text, std::size_t max_bytes = 160);

/// `printable(text)` between single quotes: "'a\nb'".
std::string quote(std::string_view text);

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

/// A change of one option that would make a refused system smaller, named as the library names
/// it, for a front end to spell as its users do (the driver's flags, the Python keywords).
struct OptionChange
{
    /// The option: a field of `DeformationOptions` as `InvalidOption::field()` names it
    /// ("constraints", "graph_energy", "graph.max_shell_vertices"), or "roi" for the region of
    /// interest the Deformer is given beside its options.
    std::string field;
    /// The value to give ("hard", "edges"); empty when the change is the user's to size (a
    /// smaller count, a region).
    std::string value;
};

/// A system refused before its factorisation because the factor would not fit in the memory
/// available. what() is `problem()` followed by the changes in the library's words;
/// `suggestions()` lets a front end name them in its own.
class TooLargeError : public SolverError
{
  public:
    TooLargeError(const std::string& problem, std::vector<OptionChange> suggestions)
        : SolverError(problem + described(suggestions)), problem_(problem),
          suggestions_(std::move(suggestions))
    {
    }

    /// \return what does not fit, with the estimate, without the suggestions.
    const std::string& problem() const { return problem_; }
    /// \return the changes that shrink the system, in the order they help most.
    const std::vector<OptionChange>& suggestions() const { return suggestions_; }

  private:
    static std::string described(const std::vector<OptionChange>& changes)
    {
        std::string text;
        for (std::size_t k = 0; k < changes.size(); ++k)
        {
            text += k == 0 ? "; it shrinks with " : k + 1 == changes.size() ? " or " : ", ";
            const OptionChange& c = changes[k];
            if (c.field == "roi")
                text += "a region of interest";
            else
                text += c.value.empty() ? "a smaller " + c.field : c.field + " = " + c.value;
        }
        return text;
    }

    std::string problem_;
    std::vector<OptionChange> suggestions_;
};

}  // namespace lapdeform

#pragma once
// The writers' output: buffered, numbers in shortest round-trip form, every hand-over checked.

#include <lapdeform/types.h>

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>

namespace lapdeform::io {

/// Throws IoError "NAME: cannot write: REASON", the reason from errno when it has one.
[[noreturn]] void fail_writing(const std::string& name);

/// Buffers output and hands it to the stream in large chunks; numbers in shortest round-trip form.
class Output
{
  public:
    Output(std::ostream& out, const std::string& name) : out_(out), name_(name)
    {
        buffer_.reserve(chunk + 64);
    }

    void text(std::string_view s)
    {
        buffer_.append(s);
        drain_if_full();
    }

    void number(double x) { put_chars(x); }
    void number(std::size_t x) { put_chars(x); }
    void number(int x) { put_chars(x); }

    /// Appends the bytes of `value` in little-endian order whatever the host's order.
    template <typename T> void little_endian(T value)
    {
        static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8,
                      "unsupported size");
        using Bits = std::conditional_t<
            sizeof(T) == 8, std::uint64_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t,
                               std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
        Bits bits;
        std::memcpy(&bits, &value, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T); ++i)
            buffer_.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
        drain_if_full();
    }

    /// Hands the buffer to the stream. \throw IoError when the stream fails.
    void drain()
    {
        out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        if (!out_)
            fail_writing(name_);
        buffer_.clear();
    }

  private:
    static constexpr std::size_t chunk = std::size_t(1) << 20;

    template <typename T> void put_chars(T x)
    {
        char chars[32];
        const auto [end, ec] = std::to_chars(chars, chars + sizeof chars, x);
        buffer_.append(chars, end);
        drain_if_full();
    }

    void drain_if_full()
    {
        if (buffer_.size() >= chunk)
            drain();
    }

    std::ostream& out_;
    const std::string& name_;
    std::string buffer_;
};

/// The point of vertex `k`. \throw IoError when a coordinate is not finite (it could not be
/// read back).
Mesh::Point finite_point(const Mesh& mesh, std::size_t k, const std::string& name);

/// The number of faces that are not deleted.
std::size_t count_faces(const Mesh& mesh);

/// "x y z\n" in shortest round-trip form: the vertex line of OBJ and OFF.
void ascii_point(Output& out, const Mesh::Point& p);

/// " i j k\n", the face's vertex indices counted from `base` (1 for OBJ, 0 for OFF).
void ascii_face(Output& out, const Mesh& mesh, Mesh::FaceHandle f, int base);

}  // namespace lapdeform::io
